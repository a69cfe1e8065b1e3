"""Projects and memberships.

A project holds a team's architectures, studies, risk and trade-off matrices, requirements, test
plan and evidence. Members have one role each:

- viewer: reads everything in the project (pages, API, results, exports);
- editor: a viewer who also creates, changes and deletes the project's objects and submits
  simulations; a job or a piece of evidence is deleted by its creator or an owner;
- owner: an editor who also manages the members and the project itself, and chooses its
  design of record: the one architecture whose evidence the requirement statuses show.

Library items (drive units, bodies, batteries, cycles) either belong to a project or, with no
project, to the shared library that every signed-in user reads and only superusers change.
Superusers act as owners of every project.
"""

from __future__ import annotations

from django.conf import settings
from django.core.exceptions import ValidationError
from django.db import IntegrityError, connection, models, transaction
from django.utils import timezone

DEFAULT_PROJECT_NAME = "Default project"


class Role(models.TextChoices):
    VIEWER = "viewer", "viewer"
    EDITOR = "editor", "editor"
    OWNER = "owner", "owner"


# What each role includes: an owner may do what an editor may, an editor what a viewer may.
RANK = {Role.VIEWER: 1, Role.EDITOR: 2, Role.OWNER: 3}


class Project(models.Model):
    name = models.CharField(max_length=200, unique=True)
    description = models.TextField(blank=True)
    created_at = models.DateTimeField(auto_now_add=True)
    members = models.ManyToManyField(
        settings.AUTH_USER_MODEL, through="Membership", related_name="projects"
    )
    design_of_record = models.ForeignKey(
        "tradestudy.Architecture",
        on_delete=models.SET_NULL,
        null=True,
        blank=True,
        related_name="+",
        help_text="the architecture whose evidence the requirement statuses show; "
        "blank: the newest evidence of any architecture",
    )

    # evstudy.projects.access: a project is seen by its members and managed by its owners
    project_path = "pk"

    class Meta:
        ordering = ["name"]

    def __str__(self) -> str:
        return self.name

    def clean(self) -> None:
        super().clean()
        problem = design_of_record_error(self, self.design_of_record)
        if problem:
            raise ValidationError({"design_of_record": problem})


def design_of_record_error(project: Project, architecture: models.Model | None) -> str | None:
    """Why ``architecture`` cannot be ``project``'s design of record (None when it can: it is
    one of the project's architectures, or none)."""
    if architecture is None:
        return None
    if project.pk is None or architecture.project_id != project.pk:
        return f"{architecture} is not an architecture of this project"
    return None


class Membership(models.Model):
    project = models.ForeignKey(Project, on_delete=models.CASCADE, related_name="memberships")
    user = models.ForeignKey(
        settings.AUTH_USER_MODEL, on_delete=models.CASCADE, related_name="memberships"
    )
    role = models.CharField(max_length=10, choices=Role)
    created_at = models.DateTimeField(auto_now_add=True)

    project_path = "project"

    class Meta:
        ordering = ["project", "user__username"]
        constraints = [
            models.UniqueConstraint(fields=["project", "user"], name="one_membership_per_user")
        ]

    def __str__(self) -> str:
        return f"{self.user} is {self.role} of {self.project}"


def default_project() -> Project:
    """The project that objects made without one go to (management commands, the admin, a
    single-team installation); made on first use."""
    return Project.objects.get(pk=default_project_id())


def default_project_id() -> int:
    """The default project's id, the project made on first use.

    Also the default of the ``project`` columns the migrations add, which run while the
    projects table may still lack fields added to Project since: so this reads and writes only
    the columns every version of the table has (id, name, description, created_at).
    """
    named = Project.objects.filter(name=DEFAULT_PROJECT_NAME).values_list("pk", flat=True)
    pk = named.first()
    if pk is None:
        quote = connection.ops.quote_name
        columns = ", ".join(quote(c) for c in ("name", "description", "created_at"))
        try:
            with transaction.atomic(), connection.cursor() as cursor:
                cursor.execute(
                    f"INSERT INTO {quote(Project._meta.db_table)} ({columns}) VALUES (%s, %s, %s)",
                    [
                        DEFAULT_PROJECT_NAME,
                        "",
                        connection.ops.adapt_datetimefield_value(timezone.now()),
                    ],
                )
        except IntegrityError:
            pass  # made at the same moment by another process
        pk = named.first()
    return pk


def unique_in_project(instance: models.Model, field: str) -> None:
    """ValidationError on ``field`` when another row of the instance's project holds the same
    value (names and identifiers are the project's own: another project may use them)."""
    value = getattr(instance, field)
    if not value or instance.project_id is None:
        return
    model = type(instance)
    clash = model._default_manager.filter(project_id=instance.project_id, **{field: value})
    if clash.exclude(pk=instance.pk).exists():
        label = model._meta.verbose_name[:1].upper() + model._meta.verbose_name[1:]
        raise ValidationError({field: f"{label} with this {field} already exists in the project."})


def project_field(*, shared: bool = False) -> models.ForeignKey:
    """The ``project`` foreign key of a project-owned model. ``shared``: no project means the
    shared library (library items only)."""
    if shared:
        return models.ForeignKey(
            Project,
            on_delete=models.PROTECT,
            null=True,
            blank=True,
            related_name="+",
            help_text="the project that owns it; empty for the shared library",
        )
    return models.ForeignKey(
        Project,
        on_delete=models.PROTECT,
        default=default_project_id,
        related_name="+",
        help_text="the project that owns it",
    )
