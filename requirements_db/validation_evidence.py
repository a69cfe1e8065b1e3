"""A validation as evidence: the section of a validation's page that lists the test cases it
verifies and attaches it to another, registered in tradestudy.validation.views.PAGE_SECTIONS
(the trade-study app knows nothing of requirements), and the view that attaches it."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.shortcuts import redirect
from django.template.loader import render_to_string
from django.views.decorators.http import require_POST

from evstudy.projects import access
from evstudy.web.roles import may_edit
from requirements_db import display
from requirements_db.forms import AttachValidationForm
from requirements_db.history import acting_as
from requirements_db.verification import verify_with_validation
from requirements_db.views import report_verdict
from tradestudy.choices import RunStatus
from tradestudy.pages import apply_errors
from tradestudy.validation.views import validation_of, validation_page


def evidence_section(request, job, state: dict | None = None) -> str:
    """The evidence a finished validation is for, and (for an editor) the form attaching it to
    a test case; ``state`` holds the bound form of a refused attach."""
    if job.status != RunStatus.SUCCEEDED:
        return ""
    evidence = list(
        access.visible(job.verifications.select_related("test_case"), request.user).order_by(
            "-judged_at"
        )
    )
    form = None
    if may_edit(request.user, job):
        form = (state or {}).get("attach_form") or AttachValidationForm(
            project_id=access.project_id_of(job)
        )
    return render_to_string(
        "requirements_db/validation_evidence.html",
        {"job": job, "evidence": evidence, "attach_form": form},
        request=request,
    )


@login_required
@require_POST
def validation_attach(request, pk):
    """Attach a succeeded validation to a test case judging one of its figures."""
    job = validation_of(request, pk)
    access.require_object(request.user, job, access.WRITE, "attaching evidence")
    form = AttachValidationForm(request.POST, project_id=access.project_id_of(job))
    if form.is_valid():
        test_case = form.cleaned_data["test_case"]
        try:
            with acting_as(request.user):
                verification = verify_with_validation(
                    test_case, job, user=request.user, note=form.cleaned_data["note"]
                )
        except ValidationError as exc:
            apply_errors(form, exc, {"validation": "test_case"}, "test_case")
        else:
            report_verdict(
                request,
                verification,
                f"{test_case.identifier}: {verification.get_verdict_display().lower()} on "
                f"{job.architecture.name} ({display.criterion_of(test_case)}, measured "
                f"{display.measured(verification)})",
            )
            return redirect("tradestudy:validation-detail", job.pk)
    return validation_page(request, job, status=400, state={"attach_form": form})
