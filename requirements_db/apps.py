"""App configuration for requirements_db; connects the change-history signal handlers and
adds its sections to other apps' pages: the evidence of a validation, and the compliance of
the architectures compared or shown."""

from django.apps import AppConfig


class RequirementsDbConfig(AppConfig):
    name = "requirements_db"
    verbose_name = "Requirements"
    default_auto_field = "django.db.models.BigAutoField"

    def ready(self) -> None:
        # Django's app registry is ready only now: the modules below import models.
        from tradestudy.architectures.views import ARCHITECTURE_SECTIONS, COMPARE_SECTIONS
        from tradestudy.validation.views import PAGE_SECTIONS

        from . import compliance_views, history, validation_evidence

        history.connect()
        # ready() may run twice: each section is added once
        for sections, section in (
            (PAGE_SECTIONS, validation_evidence.evidence_section),
            (COMPARE_SECTIONS, compliance_views.compliance_section),
            (ARCHITECTURE_SECTIONS, compliance_views.compliance_section),
        ):
            if section not in sections:
                sections.append(section)
