"""vehicle-spec/1 document -> models -> document gives back the same document."""

import copy
import json
from pathlib import Path

import pytest

from simcore.spec import parse_spec
from tests.tradestudy.conftest import INTERFACES_EXAMPLE
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture

VEHICLES_DIR = Path(__file__).resolve().parents[3] / "fixtures" / "vehicles"

MINIMAL_RWD = {
    "schema": "vehicle-spec/1",
    "name": "Minimal RWD with EPA road load",
    "notes": "only the required keys, plus this note",
    "body": {
        "mass_kg": 2268,
        "road_load": {
            "epa_A_lbf": 32.69,
            "epa_B_lbf_per_mph": 0.2393,
            "epa_C_lbf_per_mph2": 0.02023,
        },
    },
    "drive_units": [{"axle": "rear", "peak_power_kw": 216}],
}

EVERYTHING = {
    "schema": "vehicle-spec/1",
    "name": "Every block, rear unit listed first",
    "notes": {"source": "hand-written test document", "revision": 3},
    "body": {
        "mass_kg": 2750.5,
        "wheelbase_m": 3.0,
        "cg_to_front_axle_m": 1.4,
        "cg_height_m": 0,
        "tyre_rolling_radius_m": 0.37,
        "drag_coefficient": 0.3,
        "frontal_area_m2": 2.6,
        "pitch_moment_coefficient": -0.01,
        "rolling_resistance": {
            "a": 0.008,
            "b_s_per_m": 1e-05,
            "c_s2_per_m2": 0.0,
            "load_exponent": 1.0,
            "pressure_exponent": -0.3,
            "tyre_pressure_kpa": 260,
            "notes": "per-axle rolling resistance",
        },
        "tyre_friction_coefficient": 0.95,
        "wheel_inertia_kg_m2": 1.5,
        "brakes": {
            "front_share": 0.7,
            "max_deceleration_g": 1.0,
            "front_disc": {
                "max_pressure_pa": 12000000,
                "piston_diameter_m": 0.05,
                "effective_radius_m": 0.15,
                "pads_per_axle": 4,
                "notes": {"estimate": True},
            },
        },
        "notes": {"mass_kg": "measured"},
    },
    "battery": {
        "capacity_kwh": 80,
        "soc_min": 0.05,
        "soc_max": 0.95,
        "initial_soc": 0.9,
        "ocv_table": {"soc": [0, 0.5, 1], "voltage_v": [300, 350, 400]},
        "max_charge_current_a": 400,
        "notes": "pack B",
    },
    "drive_units": [
        {
            "axle": "rear",
            "name": "big unit",
            "maker": "",
            "peak_power_kw": 200,
            "rated_voltage_v": 350,
            "peak_torque_nm": 450,
            "max_speed_rpm": 14000,
            "gear_ratio": 9.5,
            "gearbox_efficiency": 0.96,
            "gearbox_loss_coefficient": 0.002,
            "rotor_inertia_kg_m2": 0.05,
            "regen_peak_torque_nm": 400,
            "regen_peak_power_kw": 150,
            "torque_speed_envelope": {
                "speed_rpm": [0, 5000, 14000],
                "torque_nm": [450, 450, 150],
            },
            "loss_model": {"kind": "coefficients", "kc": 0.05, "ki": 1.2, "kw": 2e-06, "c_w": 120},
            "thermal": {"thermal_capacity_j_per_k": 15000, "derate_start_k": 400},
            "notes": {"loss_model": "fitted to bench data"},
        },
        {
            "axle": "front",
            "name": "small unit",
            "peak_power_kw": 60,
            "loss_model": {
                "kind": "efficiency_map",
                "speed_rpm": [0, 6000, 12000],
                "torque_nm": [0, 100, 200],
                "efficiency": [[0.8, 0.85, 0.85], [0.9, 0.95, 0.93], [0.88, 0.94, 0.92]],
            },
        },
    ],
    "controller": {
        "strategy": "poir",
        "regen": False,
        "fr_rear_share": 0.7,
        "regen_soc_derate": {"full_below_soc": 0.85, "zero_at_soc": 0.95},
        "driver": {"kp_n_per_mps": 2500},
        "notes": "calibration 7",
    },
    "environment": {"ambient_temperature_k": 300, "grade": 0.01, "notes": {"site": "test track"}},
}

EXPLICIT_NULLS = {
    "schema": "vehicle-spec/1",
    "name": "FWD with explicit nulls and an empty battery",
    "body": {
        "mass_kg": 1500,
        "drag_coefficient": 0.3,
        "frontal_area_m2": 2.2,
        "rolling_resistance_coefficient": 0.01,
        "cg_to_front_axle_m": None,
    },
    "battery": {},
    "drive_units": [{"axle": "front", "peak_power_kw": 100, "gear_ratio": None}],
    "controller": None,
}

SAMPLES = {
    "interfaces_example": INTERFACES_EXAMPLE,
    "minimal_rwd": MINIMAL_RWD,
    "everything": EVERYTHING,
    "explicit_nulls": EXPLICIT_NULLS,
}
DOCUMENTS = [
    pytest.param(json.loads(path.read_text(encoding="utf-8")), id=path.stem)
    for path in sorted(VEHICLES_DIR.glob("*.json"))
] + [pytest.param(doc, id=name) for name, doc in SAMPLES.items()]


@pytest.mark.django_db
@pytest.mark.parametrize("document", DOCUMENTS)
def test_it_gives_back_the_same_document(document):
    given = copy.deepcopy(document)
    architecture = architecture_from_spec(given)
    assert given == document, "architecture_from_spec must not modify its argument"

    fresh = Architecture.objects.get(pk=architecture.pk)
    assert fresh.to_spec() == document
    # Through JSON as well, as the API and the files see it.
    assert json.loads(json.dumps(fresh.to_spec())) == document
    assert parse_spec(fresh.to_spec()).values == parse_spec(document).values


def test_it_has_the_five_reference_files():
    stems = sorted(path.stem for path in VEHICLES_DIR.glob("*.json"))
    for stem in (
        "arch1_efad_idm190_awd",
        "arch2_aam_rwd",
        "arch3_dual_idm190_awd",
        "lyriq_stock_rwd",
        "mach_e_rwd_er",
    ):
        assert stem in stems
