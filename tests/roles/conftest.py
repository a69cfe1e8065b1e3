"""The world of the role tests: project P with an owner, an editor and two viewers, project Q
whose editor is P's outsider, and one of every kind of object in P, each made when first asked
for (``world.get("run")``), so a test pays only for what it touches."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from django.apps import apps
from django.contrib.auth import get_user_model
from django.db.models import Model

from evstudy.projects.models import Membership, Project, Role
from requirements_db.models import Requirement, TestCase, TestLeg, TestLog
from requirements_db.verification import verify_with_test_log
from simcore.logdata import parse_log_csv
from tests.api.conftest import client_for, no_dispatch  # noqa: F401 (no_dispatch: a fixture)
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.choices import RunStatus
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import (
    Battery,
    CalibrationJob,
    DriveCycle,
    DriveUnit,
    RiskCase,
    RiskMatrix,
    RiskRating,
    RunSeries,
    Study,
    Sweep,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
    ValidationRun,
    VehicleBody,
)
from tradestudy.sweeps import services as sweep_services
from tradestudy.validation.services import store_drive_log

ROLES = ("owner", "editor", "viewer", "outsider")
P_NAME, Q_NAME = "Powertrain P", "Chassis Q"
COUNTED_APPS = ("projects", "tradestudy", "requirements_db")

# 31 s of a logged drive: speed and state of charge (no torque, so it fits any layout)
LOG_CSV = "time_s,speed_mps,soc\n" + "".join(
    f"{t},{min(t, 10)},{0.9 - t * 1e-4:.5f}\n" for t in range(31)
)
TEST_LOG_CSV = b"metric,value,unit\nivm60_s,6.1,s\n"
CYCLE_CSV = b"time_s,speed_mps\n0,0\n1,1\n2,2\n"
SCENARIO = "pm_power_up_nominal"
CALIBRATED = "body.drag_coefficient"

MAKERS: dict[str, Callable[[World], Any]] = {}


def maker(func: Callable[[World], Any]) -> Callable[[World], Any]:
    MAKERS[func.__name__] = func
    return func


class World:
    """Projects P and Q, their members, and P's objects on demand."""

    def __init__(self) -> None:
        self.p = Project.objects.create(name=P_NAME)
        self.q = Project.objects.create(name=Q_NAME)
        User = get_user_model()
        self.users = {}
        for name, role, project in (
            ("owner", Role.OWNER, self.p),
            ("editor", Role.EDITOR, self.p),
            ("viewer", Role.VIEWER, self.p),
            ("outsider", Role.EDITOR, self.q),
            # a second viewer of P: the membership the matrix reads, changes and removes
            ("member", Role.VIEWER, self.p),
        ):
            self.users[name] = join(User.objects.create_user(name), role, project)
        self.made: dict[str, Any] = {}

    def get(self, name: str) -> Any:
        """P's object of that kind, made the first time it is asked for."""
        if name not in self.made:
            self.made[name] = MAKERS[name](self)
        return self.made[name]

    def client(self, name: str):
        return client_for(self.users[name])

    def user(self, name: str, role: str | None = None, project: Project | None = None):
        """Another user, a member of ``project`` with ``role`` when given."""
        user = get_user_model().objects.create_user(name)
        if role is not None:
            join(user, role, project or self.p)
        return user


def key_of(obj: Model) -> str:
    """What the API calls the object in its URLs and its bodies (a UUID for studies and sweeps)."""
    return str(obj.uuid if isinstance(obj, (Study, Sweep)) else obj.pk)


def row_counts() -> dict[str, int]:
    """Rows of every model of the projects, tradestudy and requirements_db apps."""
    return {
        model._meta.label: model.objects.count()
        for label in COUNTED_APPS
        for model in apps.get_app_config(label).get_models()
    }


def row_of(obj: Model | None) -> dict | None:
    """The stored columns of ``obj`` now (None when it is gone)."""
    if obj is None:
        return None
    return type(obj).objects.filter(pk=obj.pk).values().first()


@pytest.fixture
def world(db) -> World:
    return World()


# ---------------------------------------------------------------------------------------------
# P's objects


@maker
def project(w: World) -> Project:
    return w.p


@maker
def membership(w: World) -> Membership:
    return Membership.objects.get(project=w.p, user=w.users["member"])


@maker
def drive_unit(w: World) -> DriveUnit:
    return DriveUnit.objects.create(name="DU P", peak_power_kw=50, project=w.p)


@maker
def body(w: World) -> VehicleBody:
    return VehicleBody.objects.create(
        name="Body P",
        mass_kg=2000,
        drag_coefficient=0.3,
        frontal_area_m2=2.5,
        rolling_resistance_coefficient=0.009,
        project=w.p,
    )


@maker
def battery(w: World) -> Battery:
    return Battery.objects.create(name="Pack P", capacity_kwh=75, project=w.p)


@maker
def cycle(w: World) -> DriveCycle:
    return DriveCycle.objects.create(
        name="Cycle P", time_s=[0, 1, 2], speed_mps=[0, 1, 2], project=w.p
    )


@maker
def architecture(w: World):
    document = vehicle_document()
    document["name"] = "Arch P"
    document["controller"] = {"strategy": "FR", "regen": True}
    return architecture_from_spec(document, project=w.p)


def succeeded_run(w: World, **fields):
    """A succeeded ivm60 run of P's architecture made by P's editor, with results and series
    (not simulated: the figures are made up)."""
    run = run_jobs.queue_run(w.get("architecture"), "ivm60", user=w.users["editor"], **fields)
    run.status, run.progress, run.results = RunStatus.SUCCEEDED, 100, {"ivm60_s": 6.0}
    run.save()
    arrays = {"time_s": np.array([0.0, 1.0, 2.0]), "speed_mps": np.array([0.0, 5.0, 10.0])}
    RunSeries.objects.create(
        run=run, part="ivm60", samples=3, names=list(arrays), data=RunSeries.pack(arrays)
    )
    return run


@maker
def run(w: World):
    return succeeded_run(w)


@maker
def study(w: World) -> Study:
    study = Study.objects.create(
        project=w.p, name="Study P", tests=["ivm60"], created_by=w.users["editor"]
    )
    study.architectures.set([w.get("architecture")])
    succeeded_run(w, study=study)
    return study


@maker
def risk_matrix(w: World) -> RiskMatrix:
    matrix = RiskMatrix.objects.create(name="RM P", project=w.p)
    matrix.architectures.set([w.get("architecture")])
    return matrix


@maker
def risk_case(w: World) -> RiskCase:
    return RiskCase.objects.create(matrix=w.get("risk_matrix"), name="RC P")


@maker
def risk_rating(w: World) -> RiskRating:
    return RiskRating.objects.create(
        risk_case=w.get("risk_case"),
        architecture=w.get("architecture"),
        severity=1,
        occurrence=1,
        detection=1,
    )


@maker
def trade_off_matrix(w: World) -> TradeOffMatrix:
    matrix = TradeOffMatrix.objects.create(name="TM P", project=w.p)
    matrix.architectures.set([w.get("architecture")])
    return matrix


@maker
def criterion(w: World) -> TradeOffCriterion:
    return TradeOffCriterion.objects.create(
        matrix=w.get("trade_off_matrix"), name="cost", direction="lower", weight=1
    )


@maker
def score(w: World) -> TradeOffScore:
    return TradeOffScore.objects.create(
        criterion=w.get("criterion"), architecture=w.get("architecture"), value=1.0
    )


@maker
def drive_log(w: World):
    log = parse_log_csv(LOG_CSV, name="Log P")
    return store_drive_log(log, project=w.p, user=w.users["editor"])


@maker
def validation(w: World) -> ValidationRun:
    arrays = {
        "time_s": np.array([0.0, 1.0]),
        "soc.logged": np.array([0.9, 0.8999]),
        "soc.simulated": np.array([0.9, 0.8998]),
    }
    return ValidationRun.objects.create(
        architecture=w.get("architecture"),
        log=w.get("drive_log"),
        spec=w.get("architecture").to_spec(),
        status=RunStatus.SUCCEEDED,
        progress=100,
        results={"figures": {"nccp_min": 0.99, "signals": {"soc": {"unit": "", "nccp": 0.99}}}},
        overlay_names=list(arrays),
        overlays=RunSeries.pack(arrays),
        created_by=w.users["editor"],
    )


@maker
def calibration(w: World) -> CalibrationJob:
    return CalibrationJob.objects.create(
        architecture=w.get("architecture"),
        parameters=[CALIBRATED],
        targets=[{"test": "hwfet", "metric": "energy_kwh_per_100mi", "value": 20.0}],
        spec=w.get("architecture").to_spec(),
        status=RunStatus.SUCCEEDED,
        progress=100,
        results={
            "parameters": [CALIBRATED],
            "initial": {CALIBRATED: 0.3},
            "fitted": {CALIBRATED: 0.31},
            "sigma": {CALIBRATED: 0.01},
            "at_bound": {CALIBRATED: False},
        },
        created_by=w.users["editor"],
    )


@maker
def sweep(w: World):
    """Defined by P's editor and never submitted."""
    return sweep_services.define_sweep(
        w.get("architecture"),
        [{"path": "body.mass_kg", "values": [2000, 2100]}],
        ["ivm60"],
        name="Sweep P",
        user=w.users["editor"],
    )


@maker
def requirement(w: World) -> Requirement:
    return Requirement.objects.create(
        identifier="PSC-P-1",
        title="IVM-60",
        text="IVM-60 at most 6.5 s",
        category="performance",
        metric="ivm60_s",
        comparator="<=",
        threshold=6.5,
        unit="s",
        project=w.p,
    )


@maker
def test_leg(w: World) -> TestLeg:
    return TestLeg.objects.create(
        identifier="TL-P", name="Performance", kind="performance", project=w.p
    )


@maker
def test_case(w: World) -> TestCase:
    case = TestCase.objects.create(
        identifier="TC-P-1",
        title="IVM-60",
        leg=w.get("test_leg"),
        test="ivm60",
        metric="ivm60_s",
        comparator="<=",
        threshold=6.5,
        unit="s",
        scenario=SCENARIO,
    )
    case.requirements.set([w.get("requirement")])
    return case


@maker
def test_log(w: World) -> TestLog:
    return TestLog.objects.create(
        project=w.p, name="Track P", values={"ivm60_s": 6.1}, uploaded_by=w.users["editor"]
    )


@maker
def verification(w: World):
    return verify_with_test_log(w.get("test_case"), w.get("test_log"), user=w.users["editor"])
