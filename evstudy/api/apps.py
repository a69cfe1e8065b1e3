"""App configuration for the API (it owns the Token model)."""

from django.apps import AppConfig


class ApiConfig(AppConfig):
    name = "evstudy.api"
    label = "api"
    verbose_name = "API"
    default_auto_field = "django.db.models.BigAutoField"

    def ready(self) -> None:
        from . import schema  # noqa: F401  (registers the OpenAPI extension)
