"""Shared fixtures of the tradestudy tests."""

import copy

import pytest

# The example vehicle-spec/1 document of docs/vehicle-spec.md.
INTERFACES_EXAMPLE = {
    "schema": "vehicle-spec/1",
    "name": "Architecture 1 - eFAD + iDM-190 AWD",
    "body": {
        "mass_kg": 2750,
        "wheelbase_m": 3.094,
        "cg_to_front_axle_m": 1.59,
        "cg_height_m": 0.6,
        "tyre_rolling_radius_m": 0.376,
        "drag_coefficient": 0.28,
        "frontal_area_m2": 2.73,
        "rolling_resistance_coefficient": 0.009,
    },
    "battery": {"capacity_kwh": 102, "nominal_voltage_v": 350, "initial_soc": 0.5},
    "drive_units": [
        {
            "axle": "front",
            "name": "eFAD",
            "gear_ratio": 10.08,
            "peak_power_kw": 50,
            "peak_torque_nm": 150,
        },
        {
            "axle": "rear",
            "name": "iDM-190",
            "gear_ratio": 8.28,
            "peak_power_kw": 182,
            "peak_torque_nm": 500,
        },
    ],
    "controller": {"strategy": "POIR", "regen": True},
}


@pytest.fixture
def spec_document():
    """A fresh copy of the example vehicle-spec/1 document."""
    return copy.deepcopy(INTERFACES_EXAMPLE)


@pytest.fixture
def body_values():
    """Column values of a valid vehicle body."""
    return {
        "name": "test body",
        "mass_kg": 2000.0,
        "drag_coefficient": 0.3,
        "frontal_area_m2": 2.5,
        "rolling_resistance_coefficient": 0.009,
    }
