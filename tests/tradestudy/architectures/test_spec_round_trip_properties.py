"""Any valid choice of optional numeric keys survives document -> models -> document; a NUL
character, which no database column of text or JSON may hold, is refused with the key named."""

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simcore.errors import SpecError
from simcore.spec import SCHEMA
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture

_names = itertools.count()
# Text as a document may hold it: any character but NUL (refused, see the last test).
TEXT = st.characters(exclude_characters="\x00")

# Keys whose valid range depends on another key are left to the hand-written samples.
COUPLED = {"cg_to_front_axle_m", "initial_soc", "soc_min", "soc_max", "min_voltage_v"}


def in_bounds(field):
    """Floats, and integers where the range holds some, within the schema's bounds."""
    low = field.minimum if field.minimum is not None else -10.0
    high = field.maximum if field.maximum is not None else low + 1000.0
    floats = st.floats(
        min_value=low,
        max_value=high,
        exclude_min=field.exclusive_minimum,
        exclude_max=field.exclusive_maximum,
        allow_nan=False,
        allow_infinity=False,
    )
    first, last = int(low) + 1, int(high) - 1
    return floats | st.integers(first, last) if first <= last else floats


def optional_numbers(section):
    children = SCHEMA[section].children
    keys = {
        key: in_bounds(f)
        for key, f in children.items()
        if f.kind == "number" and not f.required and key not in COUPLED
    }
    return st.fixed_dictionaries({}, optional=keys)


@pytest.mark.django_db
@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    body=optional_numbers("body"),
    battery=optional_numbers("battery"),
    unit=optional_numbers("drive_units"),
    notes=st.none()
    | st.text(TEXT, max_size=20)
    | st.dictionaries(st.text(TEXT, max_size=5), st.integers()),
)
def test_it_keeps_any_valid_set_of_optional_keys(body, battery, unit, notes):
    document = {
        "schema": "vehicle-spec/1",
        "name": f"generated {next(_names)}",
        "body": {
            "mass_kg": 2000,
            "road_load": {"epa_A_lbf": 30, "epa_B_lbf_per_mph": 0.2, "epa_C_lbf_per_mph2": 0.02},
            **body,
        },
        "battery": battery,
        "drive_units": [{"axle": "rear", "peak_power_kw": 150, **unit}],
    }
    if notes is not None:
        document["drive_units"][0]["notes"] = notes
    architecture = architecture_from_spec(document)
    assert Architecture.objects.get(pk=architecture.pk).to_spec() == document


@pytest.mark.django_db
@pytest.mark.parametrize(
    ("notes", "message"),
    [
        ("a\x00b", "drive_units[0].notes: must not contain a NUL character"),
        ({"k\x00": 1}, "drive_units[0].notes: a key must not contain a NUL character"),
    ],
)
def test_it_refuses_a_nul_character_naming_the_key_and_stores_nothing(notes, message):
    document = {
        "schema": "vehicle-spec/1",
        "name": "with a NUL",
        "body": {"mass_kg": 2000, "drag_coefficient": 0.3, "frontal_area_m2": 2.4},
        "drive_units": [{"axle": "rear", "peak_power_kw": 150, "notes": notes}],
    }
    with pytest.raises(SpecError, match=message.replace("[", r"\[").replace("]", r"\]")):
        architecture_from_spec(document)
    assert not Architecture.objects.filter(name="with a NUL").exists()
