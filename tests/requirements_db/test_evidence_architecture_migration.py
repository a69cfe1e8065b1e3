"""The data migrations: existing evidence names its source's architecture, and an existing
project gets as its design of record the architecture most of its run evidence names (ties: the
newest evidence), none without run evidence."""

import datetime as dt

import pytest
from django.db import connection
from django.db.migrations.executor import MigrationExecutor
from django.utils import timezone

from evstudy.projects.models import Project
from requirements_db.models import TestCase, TestLeg, TestLog, Verification
from requirements_db.verification import verify_scenarios, verify_with_run, verify_with_test_log
from tests.requirements_factories import architecture_named, succeeded_run

BEFORE = [
    ("requirements_db", "0007_names_from_simcore_registries"),
    ("projects", "0002_existing_users"),
]


@pytest.fixture
def migrate_again(transactional_db):
    """Calls the migrations back to BEFORE and forward again; leaves the schema at the end."""

    def run() -> None:
        MigrationExecutor(connection).migrate(BEFORE)
        executor = MigrationExecutor(connection)
        executor.migrate(executor.loader.graph.leaf_nodes())

    yield run
    executor = MigrationExecutor(connection)
    executor.migrate(executor.loader.graph.leaf_nodes())


def ivm60_case(project, identifier="TC-PERF-001"):
    leg, _ = TestLeg.objects.get_or_create(
        identifier="TL-PERF", project=project, defaults={"name": "Perf", "kind": "performance"}
    )
    return TestCase.objects.create(
        identifier=identifier,
        title="IVM-60",
        leg=leg,
        test="ivm60",
        metric="ivm60_s",
        comparator="<=",
        threshold=6.5,
        unit="s",
        scenario="pm_power_up_nominal" if identifier.endswith("9") else "",
    )


def test_it_fills_the_architecture_and_the_design_of_record_from_the_evidence(migrate_again):
    p, q, r = (Project.objects.create(name=n) for n in "PQR")
    arch1, arch2 = architecture_named("Arch 1", p), architecture_named("Arch 2", p)
    case = ivm60_case(p)
    made = [verify_with_run(case, succeeded_run(arch1, {"ivm60_s": 6.1}))]
    made += [verify_with_run(case, succeeded_run(arch2, {"ivm60_s": 6.2})) for _ in range(2)]
    on_arch1 = TestLog.objects.create(
        name="track", values={"ivm60_s": 6}, architecture=arch1, project=p
    )
    made.append(verify_with_test_log(case, on_arch1))
    made.append(
        verify_with_test_log(
            case, TestLog.objects.create(name="rig", values={"ivm60_s": 7}, project=p)
        )
    )
    made += verify_scenarios(test_cases=TestCase.objects.filter(pk=ivm60_case(p, "TC-9").pk))
    expected = [arch1.pk, arch2.pk, arch2.pk, arch1.pk, None, None]
    assert [v.architecture_id for v in made] == expected

    # R: one piece each, Arch 4's the newer one
    arch3, arch4 = architecture_named("Arch 3", r), architecture_named("Arch 4", r)
    case_r = ivm60_case(r)
    older = verify_with_run(case_r, succeeded_run(arch3, {"ivm60_s": 6.1}))
    verify_with_run(case_r, succeeded_run(arch4, {"ivm60_s": 6.1}))
    Verification.objects.filter(pk=older.pk).update(judged_at=timezone.now() - dt.timedelta(days=1))
    architecture_named("Arch Q", q)  # Q has no evidence

    migrate_again()

    assert [Verification.objects.get(pk=v.pk).architecture_id for v in made] == expected
    designs = dict(Project.objects.values_list("name", "design_of_record"))
    assert (designs["P"], designs["Q"], designs["R"]) == (arch2.pk, None, arch4.pk)
