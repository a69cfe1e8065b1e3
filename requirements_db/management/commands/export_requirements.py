"""``manage.py export_requirements [--format csv|reqif|json] [--output FILE]``: every
requirement, test leg and test case, as requirements_db.interchange writes them."""

import json
from pathlib import Path

from django.core.management.base import BaseCommand

from requirements_db import interchange


class Command(BaseCommand):
    help = "Export the requirements and the test plan as CSV, ReqIF or JSON."

    def add_arguments(self, parser):
        parser.add_argument("--format", choices=["csv", "reqif", "json"], default="csv")
        parser.add_argument("--output", type=Path, help="file to write (default: stdout)")

    def handle(self, *args, format: str, output: Path | None, **options):
        if format == "json":
            text = json.dumps(interchange.export_set(), indent=2) + "\n"
        else:
            text = interchange.export_text(format)
        if output is None:
            self.stdout.write(text, ending="")
        else:
            output.write_text(text, encoding="utf-8")
