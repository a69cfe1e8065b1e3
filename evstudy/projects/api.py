"""/api/v1/projects/ and /api/v1/memberships/: the projects a user belongs to and their members.

Any signed-in user may create a project and becomes its owner; members read the project and its
member list; owners rename it, choose its design of record (one of its architectures, whose
evidence the requirement statuses show), delete it (once it is empty) and add, change and remove
members. A member may leave a project, except its last owner.
"""

from __future__ import annotations

from django.contrib.auth import get_user_model
from rest_framework import mixins, serializers, viewsets

from evstudy.api.filters import Filter
from evstudy.api.serializers import ScopedModelSerializer, ScopedPrimaryKeyRelatedField
from tradestudy.models import Architecture

from . import access, services
from .models import Membership, Project, Role, design_of_record_error


class ProjectSerializer(serializers.ModelSerializer):
    role = serializers.SerializerMethodField(help_text="your role in the project")
    design_of_record = ScopedPrimaryKeyRelatedField(
        queryset=Architecture.objects.all(),
        required=False,
        allow_null=True,
        help_text="the architecture of the project whose evidence the requirement statuses "
        "show (owners choose it); null: the newest evidence of any architecture",
    )
    design_of_record_name = serializers.CharField(
        source="design_of_record.name", read_only=True, allow_null=True
    )

    class Meta:
        model = Project
        fields = [
            "id",
            "name",
            "description",
            "role",
            "design_of_record",
            "design_of_record_name",
            "created_at",
        ]
        read_only_fields = ["created_at"]

    def validate_design_of_record(self, value):
        problem = design_of_record_error(self.instance or Project(), value)
        if problem:
            raise serializers.ValidationError(problem)
        return value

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
    queryset = Project.objects.select_related("design_of_record")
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
