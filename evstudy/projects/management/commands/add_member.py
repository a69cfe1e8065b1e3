"""``manage.py add_member USERNAME ROLE [--project NAME]``: give a user a role in a project (the
default project unless ``--project`` names another, which is created if it does not exist)."""

from django.contrib.auth import get_user_model
from django.core.exceptions import ValidationError
from django.core.management.base import BaseCommand, CommandError

from evstudy.projects import services
from evstudy.projects.models import Membership, Project, Role, default_project


class Command(BaseCommand):
    help = "Give a user the owner, editor or viewer role in a project."

    def add_arguments(self, parser):
        parser.add_argument("username")
        parser.add_argument("role", choices=Role.values)
        parser.add_argument("--project", help="the project's name (default: the default project)")

    def handle(self, *args, username: str, role: str, project: str | None, **options):
        user = get_user_model().objects.filter(username=username).first()
        if user is None:
            raise CommandError(f"username: no user {username!r}")
        target = Project.objects.get_or_create(name=project)[0] if project else default_project()
        membership = Membership.objects.filter(project=target, user=user).first()
        try:
            if membership is None:
                Membership.objects.create(project=target, user=user, role=role)
            else:
                services.change_role(membership, role)
        except ValidationError as exc:
            raise CommandError(" ".join(exc.messages)) from None
        self.stdout.write(f"{username} is {role} of {target.name}")
