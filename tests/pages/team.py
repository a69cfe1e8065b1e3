"""The team of the role tests: the reference data in the default project P with an owner, an
editor and a viewer; an outsider who is the editor of another project Q (which holds an
architecture of its own); and one object of every kind a page shows, in P."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from django.contrib.auth import get_user_model
from django.core.files.uploadedfile import SimpleUploadedFile

from evstudy.projects.models import Project, Role, default_project
from requirements_db import interchange
from requirements_db.models import Requirement, TestCase
from requirements_db.reference_data import load_reference_data
from simcore.logdata import parse_log_csv
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.calibration import services as calibration_services
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import (
    Architecture,
    DriveCycle,
    RiskMatrix,
    Study,
    Sweep,
    TradeOffMatrix,
)
from tradestudy.validation import services as validation_services

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"
PASSWORD = "a-long-test-password-42"
ROLES = ("owner", "editor", "viewer", "outsider")
# a short logged drive: speed and state of charge (no torque: it fits any layout)
LOG_CSV = "time_s,speed_mps,soc\n" + "".join(
    f"{t},{min(t, 10)},{0.9 - t * 1e-4:.5f}\n" for t in range(31)
)


@dataclass
class Team:
    p: Project
    q: Project
    users: dict[str, Any]
    arch: Architecture
    other_arch: Architecture
    study: Study
    run: Any
    sweep: Sweep
    validation: Any
    calibration: Any
    risk: RiskMatrix
    trade_off: TradeOffMatrix
    requirement: Requirement
    scenario_case: TestCase
    run_case: TestCase
    run_requirement: Requirement
    q_arch: Architecture
    cycle: DriveCycle
    extra: dict = field(default_factory=dict)

    def detail_urls(self) -> list[str]:
        """Every page of one of P's objects: 200 for P's members, 404 for an outsider."""
        return [
            f"/studies/{self.study.uuid}/",
            f"/runs/{self.run.pk}/",
            f"/risk/{self.risk.pk}/",
            f"/trade-off/{self.trade_off.pk}/",
            f"/requirements/{self.requirement.pk}/",
            f"/sweeps/{self.sweep.uuid}/",
            f"/validations/{self.validation.pk}/",
            f"/calibrations/{self.calibration.pk}/",
            f"/projects/{self.p.pk}/",
            f"/cycles/{self.cycle.pk}/",
        ]

    def compare_url(self) -> str:
        return (
            f"/architectures/compare/?architectures={self.arch.pk}"
            f"&architectures={self.other_arch.pk}"
        )

    def list_urls(self) -> list[str]:
        """Every page that lists objects or offers them in a form."""
        return [
            "/",
            "/projects/",
            "/architectures/compare/",
            "/architectures/new/",
            "/studies/",
            "/studies/new/",
            "/sweeps/",
            "/sweeps/new/",
            "/cycles/",
            "/validations/",
            "/validations/new/",
            "/calibrations/",
            "/calibrations/new/",
            "/risk/",
            "/requirements/",
            "/requirements/matrix/",
        ]

    def markers(self) -> list[str]:
        """Names that only P's pages may show."""
        return [
            self.study.name,
            self.sweep.name,
            self.risk.name,
            self.trade_off.name,
            self.requirement.identifier,
            self.run_case.identifier,
            self.arch.name,
            self.cycle.name,
        ]

    def actions(self) -> list[tuple[str, Any]]:
        """Every POST of the pages, with data an editor of P could send: (url, data maker)."""
        arch = self.arch
        p = self.p.pk

        def csv_file(text: str, name: str = "drive.csv"):
            return SimpleUploadedFile(name, text.encode(), content_type="text/csv")

        bolt = (FIXTURES / "fastsim" / "2020_chevrolet_bolt_ev.yaml").read_bytes()
        requirements_csv = interchange.export_text("csv", project=p)
        membership = self.p.memberships.get(user=self.users["editor"])
        return [
            (
                "/architectures/compare/run-missing/",
                lambda: {"architectures": [arch.pk, self.other_arch.pk]},
            ),
            (
                "/architectures/new/",
                lambda: {
                    "project": p,
                    "name": "Refused architecture",
                    "body": arch.body_id,
                    "battery": arch.battery_id,
                    "rear_drive_unit": arch.rear_drive_unit_id,
                    "strategy": "FR",
                },
            ),
            (
                "/architectures/import-fastsim/",
                lambda: {
                    "project": p,
                    "file": SimpleUploadedFile("bolt.yaml", bolt),
                    "name": "Refused Bolt",
                },
            ),
            (
                "/studies/new/",
                lambda: {
                    "project": p,
                    "name": "Refused study",
                    "architectures": [arch.pk],
                    "tests": ["udds"],
                },
            ),
            ("/validations/new/", lambda: {"architecture": arch.pk, "file": csv_file(LOG_CSV)}),
            (
                f"/validations/{self.validation.pk}/attach/",
                lambda: {"test_case": self.run_case.pk},
            ),
            (
                "/sweeps/new/",
                lambda: {
                    "name": "Refused sweep",
                    "architecture": arch.pk,
                    "parameter_1": "body.mass_kg",
                    "values_1": "2300, 2400",
                    "tests": ["ivm60"],
                    "sense_1": "min",
                    "sense_2": "max",
                },
            ),
            (f"/sweeps/{self.sweep.uuid}/submit/", dict),
            (
                "/calibrations/new/",
                lambda: {
                    "architecture": arch.pk,
                    "parameters": ["battery.auxiliary_load_w"],
                    "max_nfev": "5",
                    "measured-TOTAL_FORMS": "1",
                    "measured-INITIAL_FORMS": "0",
                    "measured-0-test": "udds",
                    "measured-0-metric": "energy_kwh_per_100mi",
                    "measured-0-value": "24",
                },
            ),
            (
                "/requirements/import/",
                lambda: {"project": p, "file": csv_file(requirements_csv, "set.csv")},
            ),
            ("/requirements/scenarios/run/", lambda: {"project": p}),
            (
                f"/requirements/{self.run_requirement.pk}/test-cases/{self.run_case.pk}"
                "/attach-run/",
                lambda: {f"case-{self.run_case.pk}-run": str(self.run.pk)},
            ),
            (f"/test-cases/{self.scenario_case.pk}/run-scenario/", dict),
            (
                f"/projects/{p}/members/add/",
                lambda: {"username": "outsider", "role": Role.VIEWER},
            ),
            (
                f"/projects/{p}/members/{membership.pk}/role/",
                lambda: {f"member-{membership.pk}-role": Role.OWNER},
            ),
            (f"/projects/{p}/members/{membership.pk}/remove/", dict),
            (f"/projects/{p}/edit/", lambda: {"name": "Renamed", "description": ""}),
            (
                "/cycles/",
                lambda: {
                    "project": p,
                    "name": "Refused cycle",
                    "file": csv_file("time_s,speed_mps\n0,0\n1,1\n", "trace.csv"),
                },
            ),
            (f"/cycles/{self.cycle.pk}/run/", lambda: {"architecture": arch.pk}),
        ]


def user(username: str, role: str | None = None, project: Project | None = None):
    made = get_user_model().objects.create_user(username, password=PASSWORD)
    return join(made, role, project) if role else made


def make_team(*, run: bool = True) -> Team:
    """The team and P's objects; ``run``: simulate one UDDS run (the run page's figures)."""
    load_reference_data(FIXTURES)
    p = default_project()
    q = Project.objects.create(name="Other team")
    users = {
        "owner": user("owner", Role.OWNER, p),
        "editor": user("editor", Role.EDITOR, p),
        "viewer": user("viewer", Role.VIEWER, p),
        "outsider": user("outsider", Role.EDITOR, q),
    }
    arch = Architecture.objects.get(name__startswith="Architecture 2")
    other = Architecture.objects.get(name__startswith="Architecture 3")
    document = vehicle_document("arch2_aam_rwd")
    document["name"] = "Other team RWD"
    document["body"]["mass_kg"] += 1.0  # a body of Q's own library
    q_arch = architecture_from_spec(document, project=q)
    first = queue_run(arch, "udds", user=users["owner"])
    run_ = execute_run(first.id) if run else first
    log = validation_services.store_drive_log(
        parse_log_csv(LOG_CSV, name="drive"), architecture=arch, user=users["owner"]
    )
    validation = validation_services.submit_validation(arch, log, user=users["owner"])
    calibration = calibration_services.submit_calibration(
        arch,
        ["battery.auxiliary_load_w"],
        [{"test": "udds", "metric": "energy_kwh_per_100mi", "value": 24.0}],
        max_nfev=5,
        user=users["owner"],
    )
    return Team(
        p=p,
        q=q,
        users=users,
        arch=arch,
        other_arch=other,
        study=Study.objects.order_by("name").first(),
        run=run_,
        sweep=Sweep.objects.get(name__startswith="Stock LYRIQ RWD"),
        validation=validation,
        calibration=calibration,
        risk=RiskMatrix.objects.get(),
        trade_off=TradeOffMatrix.objects.get(),
        requirement=Requirement.objects.get(identifier="PSC-PM-001"),
        scenario_case=TestCase.objects.get(identifier="TC-SAFE-001"),
        run_case=TestCase.objects.get(identifier="TC-PERF-001"),
        run_requirement=Requirement.objects.get(identifier="PSC-PERF-001"),
        q_arch=q_arch,
        cycle=DriveCycle.objects.create(
            name="P's test-track loop",
            time_s=[0.0, 10.0, 20.0, 30.0],
            speed_mps=[0.0, 10.0, 10.0, 0.0],
            project=p,
        ),
    )
