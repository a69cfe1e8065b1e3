"""An installation that had users before projects existed keeps its access: everything goes
to the default project, where every user becomes an editor (superusers owners)."""

from django.conf import settings
from django.db import migrations

DEFAULT_PROJECT_NAME = "Default project"


def members_of_default_project(apps, schema_editor):
    User = apps.get_model(*settings.AUTH_USER_MODEL.split("."))
    Project = apps.get_model("projects", "Project")
    Membership = apps.get_model("projects", "Membership")
    users = list(User.objects.all())
    if not users:
        return
    project, _ = Project.objects.get_or_create(name=DEFAULT_PROJECT_NAME)
    for user in users:
        Membership.objects.get_or_create(
            project=project,
            user=user,
            defaults={"role": "owner" if user.is_superuser else "editor"},
        )


class Migration(migrations.Migration):
    dependencies = [
        ("projects", "0001_initial"),
        migrations.swappable_dependency(settings.AUTH_USER_MODEL),
    ]

    operations = [migrations.RunPython(members_of_default_project, migrations.RunPython.noop)]
