"""An architecture needs a drive unit and a controller calibration simcore accepts."""

import pytest
from django.core.exceptions import ValidationError
from django.db import IntegrityError, transaction

from tradestudy.models import Architecture, DriveUnit, VehicleBody

pytestmark = pytest.mark.django_db


@pytest.fixture
def body(body_values):
    return VehicleBody.objects.create(**body_values)


@pytest.fixture
def unit():
    return DriveUnit.objects.create(name="rear unit", peak_power_kw=150)


def errors_of(instance):
    with pytest.raises(ValidationError) as caught:
        instance.full_clean()
    return caught.value.message_dict


def test_it_refuses_an_architecture_without_drive_units(body):
    errors = errors_of(Architecture(name="no motor", body=body))
    assert errors == {
        "front_drive_unit": ["an architecture needs a front or a rear drive unit (or both)"]
    }


def test_it_cannot_store_an_architecture_without_drive_units(body):
    with pytest.raises(IntegrityError), transaction.atomic():
        Architecture.objects.create(name="no motor", body=body)


def test_it_refuses_an_unknown_strategy_on_the_controller_field(body, unit):
    architecture = Architecture(
        name="x", body=body, rear_drive_unit=unit, controller={"strategy": "XX"}
    )
    errors = errors_of(architecture)
    assert list(errors) == ["controller"]
    assert errors["controller"][0].startswith("controller.strategy: must be one of FR, TA, UO")


def test_it_refuses_a_bad_environment_on_its_field(body, unit):
    architecture = Architecture(name="x", body=body, rear_drive_unit=unit, environment={"grade": 2})
    assert errors_of(architecture) == {"environment": ["environment.grade: must be < 1 (got 2)"]}


def test_it_accepts_a_rear_drive_only_architecture(body, unit):
    architecture = Architecture(name="RWD", body=body, rear_drive_unit=unit)
    architecture.full_clean()
    architecture.save()
    assert architecture.layout == "RWD"
    assert architecture.strategy == "FR"  # simcore's default
    assert architecture.to_spec() == {
        "schema": "vehicle-spec/1",
        "name": "RWD",
        "body": {
            "mass_kg": 2000.0,
            "drag_coefficient": 0.3,
            "frontal_area_m2": 2.5,
            "rolling_resistance_coefficient": 0.009,
        },
        "drive_units": [{"axle": "rear", "name": "rear unit", "peak_power_kw": 150.0}],
    }
