"""``manage.py import_requirements FILE [--format csv|reqif]``: create or update requirements,
test legs and test cases from a CSV or ReqIF file (all or nothing; an error names the line or
element)."""

from pathlib import Path

from django.core.management.base import BaseCommand, CommandError

from requirements_db import interchange


class Command(BaseCommand):
    help = "Import requirements and the test plan from a CSV or ReqIF file."

    def add_arguments(self, parser):
        parser.add_argument("file", type=Path)
        parser.add_argument(
            "--format", choices=["csv", "reqif"], help="default: from the file's name or content"
        )

    def handle(self, *args, file: Path, format: str | None, **options):
        try:
            text = file.read_text(encoding="utf-8-sig")
        except FileNotFoundError:
            raise CommandError(f"{file}: no such file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise CommandError(f"{file}: cannot read ({exc.__class__.__name__})") from None
        try:
            counts = interchange.import_text(
                text,
                format or interchange.guess_format(file.name, text),
                actor="import_requirements",
            )
        except interchange.RequirementSetError as exc:
            raise CommandError(f"{file}: {exc}") from None
        self.stdout.write(f"{counts['created']} created, {counts['changed']} changed")
