"""/api/v1/projects/ and /api/v1/memberships/: the projects a user belongs to and their members.

Any signed-in user may create a project and becomes its owner; members read the project and its
member list; owners rename it, delete it (once it is empty) and add, change and remove members.
A member may leave a project, except its last owner.
"""

from __future__ import annotations

from django.contrib.auth import get_user_model
from rest_framework import mixins, serializers, viewsets

from evstudy.api.filters import Filter
from evstudy.api.serializers import ScopedModelSerializer, ScopedPrimaryKeyRelatedField

from . import access, services
from .models import Membership, Project, Role


class ProjectSerializer(serializers.ModelSerializer):
    role = serializers.SerializerMethodField(help_text="your role in the project")

    class Meta:
        model = Project
        fields = ["id", "name", "description", "role", "created_at"]
        read_only_fields = ["created_at"]

    def get_role(self, obj) -> str | None:
        request = self.context.get("request")
        return access.role_in(request.user, obj.pk) if request else None


class MembershipSerializer(ScopedModelSerializer):
    project = ScopedPrimaryKeyRelatedField(queryset=Project.objects.all())
    user = serializers.SlugRelatedField(
        slug_field="username",
        queryset=get_user_model().objects.all(),
        help_text="the member's username",
    )

    class Meta:
        model = Membership
        fields = ["id", "project", "user", "role", "created_at"]
        read_only_fields = ["created_at"]

    def validate(self, attrs):
        request = self.context["request"]
        if self.instance is None:
            # the owner role first, so a refusal names the role it takes
            access.require(request.user, attrs["project"].pk, access.MANAGE, "adding members")
        attrs = super().validate(attrs)
        if self.instance is not None:
            for field in ("project", "user"):
                if field in attrs and attrs[field] != getattr(self.instance, field):
                    raise serializers.ValidationError({field: ["cannot be changed"]})
        return attrs

    def update(self, instance, validated_data):
        if "role" in validated_data:
            services.change_role(instance, validated_data["role"])
        return instance


class ProjectViewSet(viewsets.ModelViewSet):
    queryset = Project.objects.all()
    serializer_class = ProjectSerializer
    write_role = access.MANAGE  # changing or deleting a project is for its owners
    query_filters = {"name": Filter("name")}

    def perform_create(self, serializer):
        data = serializer.validated_data
        serializer.instance = services.create_project(
            self.request.user, data["name"], data.get("description", "")
        )


class MembershipViewSet(
    mixins.CreateModelMixin,
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.UpdateModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    queryset = Membership.objects.select_related("user", "project")
    serializer_class = MembershipSerializer
    write_role = access.MANAGE
    query_filters = {
        "project": Filter("project_id", int),
        "user": Filter("user__username", description="only this username's memberships"),
        "role": Filter("role", choices=tuple(Role.values)),
    }

    def check_object_permissions(self, request, obj):
        # a member may leave (delete their own membership) without being an owner
        if request.method == "DELETE" and obj.user_id == request.user.pk:
            return
        super().check_object_permissions(request, obj)

    def perform_destroy(self, instance):
        services.remove_member(instance)


ROUTES = [
    ("projects", ProjectViewSet, "project"),
    ("memberships", MembershipViewSet, "membership"),
]
