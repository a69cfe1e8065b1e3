"""Bodies, batteries and drive units refuse bad values with an error on the field at fault."""

import pytest
from django.core.exceptions import ValidationError

from simcore.spec import SCHEMA
from tradestudy.models import Battery, DriveUnit, VehicleBody


def errors_of(instance):
    with pytest.raises(ValidationError) as caught:
        instance.full_clean()
    return caught.value.message_dict


def test_it_refuses_a_negative_mass(body_values):
    errors = errors_of(VehicleBody(**{**body_values, "mass_kg": -5}))
    assert errors == {"mass_kg": ["mass_kg must be > 0 (got -5)"]}


def test_it_refuses_a_gear_ratio_of_zero():
    errors = errors_of(DriveUnit(peak_power_kw=100, gear_ratio=0))
    assert errors == {"gear_ratio": ["gear_ratio must be > 0 (got 0)"]}


@pytest.mark.parametrize("soc", [-0.1, 1.2])
def test_it_refuses_a_soc_outside_0_1(soc):
    errors = errors_of(Battery(name="pack", initial_soc=soc))
    assert errors == {"initial_soc": [f"initial_soc must be >= 0 and <= 1 (got {soc:g})"]}


def test_it_refuses_a_soc_window_upside_down():
    errors = errors_of(Battery(name="pack", soc_min=0.6, soc_max=0.4, initial_soc=0.5))
    assert errors == {"soc_min": ["must be less than battery.soc_max"]}


def test_it_refuses_an_incomplete_loss_model():
    unit = DriveUnit(peak_power_kw=100, loss_model={"kind": "coefficients", "kc": 0.1})
    assert errors_of(unit) == {"loss_model": ["ki: is required for kind 'coefficients'"]}


def test_it_refuses_a_body_without_any_road_load(body_values):
    del body_values["drag_coefficient"]
    errors = errors_of(VehicleBody(**body_values))
    assert errors == {"drag_coefficient": ["is required unless body.road_load is given"]}


def test_it_refuses_notes_that_are_not_text_or_an_object():
    assert errors_of(DriveUnit(peak_power_kw=100, notes=[1, 2])) == {
        "notes": ["must be a string or an object"]
    }


def test_it_accepts_a_valid_row_of_each_kind(body_values):
    VehicleBody(**body_values).full_clean()
    Battery(name="pack", capacity_kwh=102, initial_soc=0.5).full_clean()
    DriveUnit(name="eFAD", peak_power_kw=50, gear_ratio=10.08).full_clean()


def _lower_bound_cases():
    """Every numeric body/battery/drive-unit key with a lower bound in simcore's schema."""
    sections = {"body": VehicleBody, "battery": Battery, "drive_units": DriveUnit}
    for section, model in sections.items():
        for key, field in SCHEMA[section].children.items():
            if field.kind == "number" and field.minimum is not None and key in model.spec_keys():
                bad = field.minimum if field.exclusive_minimum else field.minimum - 1
                yield pytest.param(model, key, bad, id=f"{section}.{key}")


@pytest.mark.parametrize(("model", "key", "bad"), list(_lower_bound_cases()))
def test_it_takes_its_lower_bounds_from_the_simcore_schema(model, key, bad, body_values):
    values = {
        VehicleBody: body_values,
        Battery: {"name": "pack"},
        DriveUnit: {"peak_power_kw": 100},
    }[model]
    errors = errors_of(model(**{**values, key: bad}))
    assert list(errors) == [key]
    assert errors[key][0].startswith(f"{key} must be ")
