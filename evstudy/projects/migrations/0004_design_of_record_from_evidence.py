"""An existing project with evidence gets a design of record: the architecture of its own that
most of its run evidence (evidence judged on a simulation run) names; between architectures
named equally often, the one with the newest such evidence, then the one made first. A project
without run evidence keeps none, and its statuses follow the newest evidence of any
architecture, as they did before."""

from django.db import migrations
from django.db.models import Count, Max


def design_of_record_from_evidence(apps, schema_editor):
    Project = apps.get_model("projects", "Project")
    Verification = apps.get_model("requirements_db", "Verification")
    for project in Project.objects.filter(design_of_record__isnull=True):
        named = (
            Verification.objects.filter(
                run__isnull=False,
                test_case__leg__project=project,
                architecture__project=project,
            )
            .values("architecture")
            .annotate(pieces=Count("id"), newest=Max("judged_at"))
            .order_by("-pieces", "-newest", "architecture")
        )
        chosen = named.first()
        if chosen is not None:
            project.design_of_record_id = chosen["architecture"]
            project.save(update_fields=["design_of_record"])


class Migration(migrations.Migration):
    dependencies = [
        ("projects", "0003_design_of_record"),
        ("requirements_db", "0009_verification_architecture_from_sources"),
    ]

    operations = [migrations.RunPython(design_of_record_from_evidence, migrations.RunPython.noop)]
