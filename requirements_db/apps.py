"""App configuration for requirements_db; connects the change-history signal handlers."""

from django.apps import AppConfig


class RequirementsDbConfig(AppConfig):
    name = "requirements_db"
    verbose_name = "Requirements"
    default_auto_field = "django.db.models.BigAutoField"

    def ready(self) -> None:
        from . import history

        history.connect()
