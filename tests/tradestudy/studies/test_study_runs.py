"""Runs executed in-process: the claim, the results, the frozen spec, reuse of current runs."""

from io import StringIO

import pytest
from django.core.exceptions import ValidationError
from django.core.management import call_command

from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Run, Study
from tradestudy.studies.services import execute_run, queue_run, run_study_inline, study_combinations

pytestmark = pytest.mark.django_db


@pytest.fixture
def architecture(spec_document):
    spec_document["controller"] = {"strategy": "FR", "regen": True}
    return architecture_from_spec(spec_document)


def test_it_stores_the_results_of_a_run(architecture):
    run = execute_run(queue_run(architecture, "ivm60").id)
    assert run.status == "succeeded"
    assert run.progress == 100
    assert run.error == ""
    assert run.results["test"] == "ivm60"
    assert 2.0 < run.results["ivm60_s"] < 15.0
    assert run.started_at <= run.finished_at
    assert run.spec == architecture.to_spec()
    assert run.simcore_version


def test_it_does_not_run_a_run_twice(architecture):
    run = execute_run(queue_run(architecture, "braking").id)
    finished_at = run.finished_at
    again = execute_run(run.id)
    assert (again.status, again.finished_at) == ("succeeded", finished_at)


def test_it_marks_a_run_failed_with_the_reason(architecture):
    run = queue_run(architecture, "udds", strategy="FR")
    Run.objects.filter(id=run.id).update(spec={**run.spec, "drive_units": []})
    run = execute_run(run.id)
    assert run.status == "failed"
    assert run.error == "drive_units: must be a non-empty list"
    assert run.results is None


def test_it_plans_one_run_per_combination(architecture):
    study = Study.objects.create(
        name="s", tests=["udds", "hwfet"], strategies=["FR", "TA"], regen_options=[True, False]
    )
    study.architectures.set([architecture])
    assert len(study_combinations(study)) == 8
    study.strategies, study.regen_options = [], []
    assert study_combinations(study) == [
        (architecture, "udds", "", None),
        (architecture, "hwfet", "", None),
    ]


def test_it_reuses_current_runs_and_reruns_after_a_spec_change(architecture, spec_document):
    study = Study.objects.create(name="s", tests=["ivm60", "braking"])
    study.architectures.set([architecture])
    assert run_study_inline(study) == (2, 0, 0)
    assert run_study_inline(study) == (0, 0, 2)

    spec_document["body"]["mass_kg"] = 2900
    spec_document["controller"] = {"strategy": "FR", "regen": True}
    architecture_from_spec(spec_document, architecture=architecture)
    assert run_study_inline(study) == (2, 0, 0)
    assert Run.objects.filter(study=study).count() == 4
    assert run_study_inline(study, force=True) == (2, 0, 0)


def test_it_refuses_a_study_with_an_unknown_test(architecture):
    study = Study(name="bad", tests=["ivm60", "moon"])
    with pytest.raises(ValidationError) as caught:
        study.full_clean()
    assert list(caught.value.message_dict) == ["tests"]


def test_it_runs_the_reference_study_from_the_command_line():
    call_command("load_reference_data", verbosity=0)
    out = StringIO()
    call_command("run_reference_study", "--study", "Reference study", stdout=out, stderr=StringIO())
    assert out.getvalue().startswith("Reference study: 40 run, ")
    assert Run.objects.filter(study__name="Reference study").count() == 40
    out = StringIO()
    call_command("run_reference_study", "--study", "Reference study", stdout=out, stderr=StringIO())
    succeeded = Run.objects.filter(study__name="Reference study", status="succeeded").count()
    assert out.getvalue().endswith(f"{succeeded} already current\n")
