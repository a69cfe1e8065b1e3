"""``manage.py load_reference_data``: load the shipped fixtures; a second run changes nothing."""

from pathlib import Path

from django.conf import settings
from django.core.exceptions import ValidationError
from django.core.management.base import BaseCommand, CommandError

from requirements_db.reference_data import load_reference_data
from simcore.errors import SimcoreInputError


class Command(BaseCommand):
    help = "Load drive cycles, reference architectures, requirements and risk matrices."

    def add_arguments(self, parser):
        parser.add_argument(
            "--fixtures-dir", type=Path, default=Path(settings.BASE_DIR) / "fixtures"
        )

    def handle(self, *args, fixtures_dir: Path, **options):
        if not fixtures_dir.is_dir():
            raise CommandError(f"--fixtures-dir: no such directory: {fixtures_dir}")
        try:
            report = load_reference_data(fixtures_dir)
        except (SimcoreInputError, ValidationError) as exc:
            raise CommandError(str(exc)) from None
        if report.total == 0:
            self.stdout.write("Reference data already loaded; nothing changed.")
            return
        for what, count in report.written.items():
            if count:
                self.stdout.write(f"{what}: {count} written")
