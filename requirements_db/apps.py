"""App configuration for requirements_db; connects the change-history signal handlers
and adds the evidence section to a validation's page."""

from django.apps import AppConfig


class RequirementsDbConfig(AppConfig):
    name = "requirements_db"
    verbose_name = "Requirements"
    default_auto_field = "django.db.models.BigAutoField"

    def ready(self) -> None:
        # Django's app registry is ready only now: the modules below import models.
        from tradestudy.validation.views import PAGE_SECTIONS

        from . import history, validation_evidence

        history.connect()
        if validation_evidence.evidence_section not in PAGE_SECTIONS:  # ready() may run twice
            PAGE_SECTIONS.append(validation_evidence.evidence_section)
