"""``manage.py create_api_token USERNAME``: a new API key for the user (created if needed).

Prints only the key on stdout, so a script can capture it: ``KEY=$(manage.py create_api_token
ci)``. The key is stored hashed and cannot be shown again.
"""

from django.contrib.auth import get_user_model
from django.core.management.base import BaseCommand, CommandError

from evstudy.api.models import Token


class Command(BaseCommand):
    help = "Create an API token for USERNAME (the user is created if it does not exist)."

    def add_arguments(self, parser):
        parser.add_argument("username")
        parser.add_argument("--name", default="", help="what the key is for")

    def handle(self, *args, username: str, name: str, **options):
        if not username.strip():
            raise CommandError("USERNAME must not be empty")
        user_model = get_user_model()
        user, created = user_model.objects.get_or_create(**{user_model.USERNAME_FIELD: username})
        if created:
            user.set_unusable_password()
            user.save(update_fields=["password"])
            self.stderr.write(f"created user {username}")
        _, key = Token.objects.issue(user, name=name)
        self.stdout.write(key)
