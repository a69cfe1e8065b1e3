"""The library, risk and requirement endpoints: the same CRUD behaviour on each."""

import pytest

from evstudy.projects.models import default_project
from requirements_db.models import Requirement, TestCase, TestLeg
from tests.api.base import CreateTests, DeleteTests, ListGetTests, UpdateTests
from tradestudy.models import (
    Battery,
    DriveCycle,
    DriveUnit,
    RiskCase,
    RiskMatrix,
    RiskRating,
    TradeOffCriterion,
    TradeOffMatrix,
    VehicleBody,
)

pytestmark = pytest.mark.django_db


class TestDriveUnits(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/drive-units/"
    model = DriveUnit
    update_data = {"gear_ratio": 9.5}
    bad_create = ("gear_ratio", 0)

    def create_data(self):
        return {"name": "iDM-190", "peak_power_kw": 182, "peak_torque_nm": 500}

    def make(self):
        return DriveUnit.objects.create(name="eFAD", peak_power_kw=50, project=default_project())


class TestBodies(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/bodies/"
    model = VehicleBody
    update_data = {"mass_kg": 2100.0}
    bad_create = ("mass_kg", -5)

    def create_data(self):
        return {
            "name": "SUV",
            "mass_kg": 2000,
            "drag_coefficient": 0.3,
            "frontal_area_m2": 2.5,
            "rolling_resistance_coefficient": 0.009,
        }

    def make(self):
        return VehicleBody.objects.create(
            **{**self.create_data(), "name": "made"}, project=default_project()
        )


class TestBatteries(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/batteries/"
    model = Battery
    update_data = {"capacity_kwh": 90.0}
    bad_create = ("initial_soc", 1.5)

    def create_data(self):
        return {"name": "pack", "capacity_kwh": 102, "nominal_voltage_v": 350}

    def make(self):
        return Battery.objects.create(name="made", capacity_kwh=75, project=default_project())


class TestCycles(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/cycles/"
    model = DriveCycle
    update_data = {"description": "a short trace"}
    bad_create = ("time_s", [0, 2, 1])

    def create_data(self):
        return {"name": "ramp", "time_s": [0, 1, 2], "speed_mps": [0, 1, 2]}

    def make(self):
        return DriveCycle.objects.create(
            name="made", time_s=[0, 1], speed_mps=[0, 1], project=default_project()
        )


class TestRiskMatrices(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/risk-matrices/"
    model = RiskMatrix
    update_data = {"description": "candidates"}
    bad_create = ("architectures", [999])

    @pytest.fixture(autouse=True)
    def _architecture(self, architecture):
        self.architecture = architecture

    def create_data(self):
        return {"name": "m", "architectures": [self.architecture.pk]}

    def make(self):
        return RiskMatrix.objects.create(name="made")


class TestRiskRatings(ListGetTests, CreateTests, UpdateTests):
    url = "/api/v1/risk-ratings/"
    model = RiskRating
    update_data = {"severity": 4}
    bad_create = ("severity", 11)

    @pytest.fixture(autouse=True)
    def _case(self, architecture):
        self.architecture = architecture
        self.case = RiskCase.objects.create(matrix=RiskMatrix.objects.create(name="m"), name="c")

    def create_data(self):
        return {
            "risk_case": self.case.pk,
            "architecture": self.architecture.pk,
            "severity": 3,
            "occurrence": 2,
            "detection": 5,
        }

    def make(self):
        return RiskRating.objects.create(
            risk_case=self.case,
            architecture=self.architecture,
            severity=1,
            occurrence=1,
            detection=1,
        )

    def test_it_gives_the_rpn(self, api):
        row = self.make()
        assert api.get(self.detail_url(row)).json()["rpn"] == 1


class TestTradeOffCriteria(ListGetTests, CreateTests, UpdateTests):
    url = "/api/v1/trade-off-criteria/"
    model = TradeOffCriterion
    update_data = {"weight": 2.0}
    bad_create = ("metric", "")

    @pytest.fixture(autouse=True)
    def _matrix(self, db):
        self.matrix = TradeOffMatrix.objects.create(name="t")

    def create_data(self):
        return {
            "matrix": self.matrix.pk,
            "name": "IVM-60",
            "kind": "simulated",
            "metric": "ivm60_s",
            "test": "ivm60",
            "direction": "lower",
            "weight": 1,
        }

    def make(self):
        return TradeOffCriterion.objects.create(
            matrix=self.matrix, name="cost", direction="lower", weight=1
        )


class TestRequirements(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/requirements/"
    model = Requirement
    update_data = {"threshold": 6.0}
    bad_create = ("comparator", "")

    def create_data(self):
        return {
            "identifier": "PSC-PERF-009",
            "title": "IVM-60",
            "text": "IVM-60 at most 6.5 s",
            "category": "performance",
            "metric": "ivm60_s",
            "comparator": "<=",
            "threshold": 6.5,
            "unit": "s",
        }

    def make(self):
        return Requirement.objects.create(**{**self.create_data(), "identifier": "PSC-1"})

    def test_it_records_the_token_user_in_the_history(self, api, owner):
        row = self.make()
        api.patch(self.detail_url(row), {"threshold": 6.1}, format="json")
        history = api.get(f"{self.detail_url(row)}history/").json()
        assert history[0]["changed_by_name"] == owner.username
        assert history[0]["changes"] == {"threshold": [6.5, 6.1]}


class TestTestCases(ListGetTests, CreateTests, UpdateTests, DeleteTests):
    url = "/api/v1/test-cases/"
    model = TestCase
    update_data = {"threshold": 6.0}
    bad_create = ("required_signals", "speed")

    @pytest.fixture(autouse=True)
    def _leg(self, db):
        self.leg = TestLeg.objects.create(identifier="TL-P", name="Perf", kind="performance")

    def create_data(self):
        return {
            "identifier": "TC-9",
            "title": "IVM",
            "leg": self.leg.pk,
            "test": "ivm60",
            "metric": "ivm60_s",
            "comparator": "<=",
            "threshold": 6.5,
        }

    def make(self):
        return TestCase.objects.create(
            identifier="TC-1",
            title="t",
            leg=self.leg,
            metric="ivm60_s",
            comparator="<=",
            threshold=6.5,
        )
