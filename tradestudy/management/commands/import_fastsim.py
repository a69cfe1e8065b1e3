"""``manage.py import_fastsim FILE.yaml [--name NAME] [--project PROJECT]``: a FASTSim 3 vehicle
as an architecture (the mapping is docs/fastsim-import.md), in the default project unless
``--project`` names another."""

from pathlib import Path

from django.core.exceptions import ValidationError
from django.core.management.base import BaseCommand, CommandError

from evstudy.projects.models import Project, default_project
from simcore.errors import SimcoreInputError
from simcore.fastsim_import import load_fastsim_yaml
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture


class Command(BaseCommand):
    help = "Import a FASTSim 3 vehicle file (YAML) as a new architecture."

    def add_arguments(self, parser):
        parser.add_argument("file", type=Path)
        parser.add_argument("--name", help="the architecture's name (default: FASTSim's)")
        parser.add_argument("--project", help="the project's name (default: the default project)")

    def handle(self, *args, file: Path, name: str | None, project: str | None, **options):
        target = None
        if project:
            target = Project.objects.filter(name=project).first()
            if target is None:
                raise CommandError(f"--project: no project named {project!r}")
        try:
            document = load_fastsim_yaml(file)
        except SimcoreInputError as exc:
            raise CommandError(f"{file}: {exc}") from None
        if name:
            document["name"] = name
        if Architecture.objects.filter(
            project=target or default_project(), name=document["name"]
        ).exists():
            raise CommandError(
                f"an architecture named {document['name']!r} exists already (give --name)"
            )
        try:
            architecture = architecture_from_spec(document, project=target)
        except (SimcoreInputError, ValidationError) as exc:
            raise CommandError(f"{file}: {exc}") from None
        self.stdout.write(f"architecture {architecture.pk}: {architecture.name}")
