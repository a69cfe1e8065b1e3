"""Existing evidence names the architecture of its source: a run's or a validation's
architecture, a test log's (which may be none); a scenario verdict names none. A test log
whose architecture was changed after the verdict gives the one it names now, the only one
recorded."""

from django.db import migrations
from django.db.models import OuterRef, Subquery

SOURCES = (
    ("run", "tradestudy", "Run"),
    ("test_log", "requirements_db", "TestLog"),
    ("validation", "tradestudy", "ValidationRun"),
)


def architecture_from_sources(apps, schema_editor):
    Verification = apps.get_model("requirements_db", "Verification")
    for field, app_label, model_name in SOURCES:
        source = apps.get_model(app_label, model_name)
        architecture = source.objects.filter(pk=OuterRef(f"{field}_id")).values("architecture_id")
        Verification.objects.filter(**{f"{field}__isnull": False}).update(
            architecture_id=Subquery(architecture[:1])
        )


class Migration(migrations.Migration):
    dependencies = [
        ("requirements_db", "0008_verification_architecture"),
        ("tradestudy", "0008_one_job_base"),
    ]

    operations = [migrations.RunPython(architecture_from_sources, migrations.RunPython.noop)]
