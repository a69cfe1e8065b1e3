"""FASTSim 3 vehicle import: the mapping on the shipped Bolt file, and (with fastsim installed)
simcore's UDDS and HWFET energy for the imported Bolt against FASTSim's own run."""

import copy
from pathlib import Path

import numpy as np
import pytest

from simcore import SimcoreInputError, builtin_cycle, parse_spec, run_test, simulate
from simcore.fastsim_import import import_fastsim_vehicle, load_fastsim_yaml, parse_fastsim_yaml
from simcore.strategies import make_strategy
from simcore.units import J_PER_KWH, MILE_M
from simcore.vehicle import Vehicle

BOLT_YAML = (
    Path(__file__).resolve().parents[2] / "fixtures" / "fastsim" / "2020_chevrolet_bolt_ev.yaml"
)
BOLT_RESOURCE = "2020 Chevrolet Bolt EV thrml.yaml"


@pytest.fixture(scope="module")
def bolt():
    return load_fastsim_yaml(BOLT_YAML)


@pytest.fixture(scope="module")
def bolt_data():
    yaml = pytest.importorskip("yaml")
    return yaml.safe_load(BOLT_YAML.read_text())


def test_it_maps_the_shipped_bolt_file(bolt):
    spec = parse_spec(bolt)
    body, battery = spec.body, spec.battery
    assert bolt["name"] == "2020 Chevrolet Bolt EV"
    assert body["mass_kg"] == pytest.approx(1626.129)
    assert body["drag_coefficient"] == 0.309
    assert body["frontal_area_m2"] == pytest.approx(2.396898)
    assert body["rolling_resistance_coefficient"] == pytest.approx(0.0077672, rel=1e-4)
    assert body["tyre_rolling_radius_m"] == 0.3234
    assert body["wheel_inertia_kg_m2"] == 0.815
    assert body["tyre_friction_coefficient"] == 0.7
    # FWD with 59 % on the driven (front) axle: b = 0.59 L, a = 0.41 L
    assert body["cg_to_front_axle_m"] == pytest.approx(0.41 * 2.60096, rel=1e-6)
    assert battery["capacity_kwh"] == pytest.approx(66.0)
    assert battery["max_discharge_power_kw"] == 165.0
    assert battery["auxiliary_load_w"] == 250.0
    assert battery["initial_soc"] == 0.5
    (unit,) = spec.drive_units
    assert unit["axle"] == "front"
    assert unit["peak_power_kw"] == pytest.approx(149.139974)
    assert unit["gearbox_efficiency"] == 0.98
    assert unit["gearbox_loss_coefficient"] == 0.0
    assert unit["rotor_inertia_kg_m2"] == 0.0
    assert "FASTSim" in bolt["notes"]["source"]
    # FASTSim's standard air: 22 C at 180 m
    assert Vehicle(spec).air_density_kg_m3 == pytest.approx(1.1728, abs=2e-4)


def test_the_loss_map_follows_fastsims_efficiency_curve(bolt, bolt_data):
    curve = bolt_data["pt_type"]["BEV"]["em"]["eff_interp_achieved"]["data"]
    frac, eta = np.asarray(curve["grid"][0]), np.asarray(curve["values"])
    unit = Vehicle(parse_spec(bolt)).front
    p_max = unit.peak_power_w
    rng = np.random.default_rng(0)
    w = rng.uniform(50.0, 1200.0, 200)  # rad/s
    t = rng.uniform(1.0, unit.peak_torque_nm, 200)
    t = np.minimum(t, unit.max_torque_nm(w))
    p = t * w
    expected = p * (1.0 / np.interp(p / p_max, frac, eta) - 1.0)
    got = unit.loss(t, w)
    # bilinear interpolation over (speed, torque) of a loss piecewise smooth in T w
    assert np.max(np.abs(got - expected) / p) < 3e-3
    assert np.percentile(np.abs(got - expected) / p, 99) < 1.5e-3
    assert unit.loss(np.zeros(3), np.array([0.0, 300.0, 900.0])).tolist() == [0.0, 0.0, 0.0]


def test_awd_splits_the_machine_between_the_axles(bolt_data):
    data = copy.deepcopy(bolt_data)
    data["chassis"]["drive_type"] = "AWD"
    doc = import_fastsim_vehicle(data)
    units = {u["axle"]: u for u in doc["drive_units"]}
    assert set(units) == {"front", "rear"}
    assert units["front"]["peak_power_kw"] == pytest.approx(149.139974 / 2)
    assert doc["controller"]["fr_rear_share"] == 0.5
    # the same operating point per unit: the same energy as the single machine
    single = run_test(parse_spec(import_fastsim_vehicle(bolt_data)), "udds")
    split = run_test(parse_spec(doc), "udds")
    assert split["energy_kwh_per_100mi"] == pytest.approx(single["energy_kwh_per_100mi"], rel=2e-3)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda d: d["chassis"].update(drive_type="4WD"), "chassis.drive_type"),
        (lambda d: d.update(mass_kilograms=None), "mass_kilograms is null"),
        (lambda d: d["chassis"].pop("drag_coef"), "chassis.drag_coef is missing"),
        (lambda d: d.update(pt_type={"Conv": {}}), "only BEV"),
        (
            lambda d: d["pt_type"]["BEV"]["em"]["eff_interp_achieved"]["data"].update(values=[1]),
            "eff_interp_achieved",
        ),
    ],
)
def test_a_file_it_cannot_map_is_named(bolt_data, change, words):
    data = copy.deepcopy(bolt_data)
    change(data)
    with pytest.raises(SimcoreInputError, match=words):
        import_fastsim_vehicle(data)


def test_bad_yaml_is_named():
    pytest.importorskip("yaml")
    with pytest.raises(SimcoreInputError, match="bad YAML at line 2"):
        parse_fastsim_yaml("name: x\n  : [unclosed\n")


def _fastsim_kwh_per_mi(fsim, veh, cycle: str) -> float:
    sd = fsim.SimDrive(veh, fsim.Cycle.from_resource(f"{cycle}.csv"))
    sd.walk()
    state = sd.to_dict()["veh"]
    res = state["pt_type"]["BEV"]["res"]["state"]
    # DC electrical energy out of the battery terminals (traction + aux), per mile driven
    return (
        res["energy_out_electrical_joules"] / J_PER_KWH / (state["state"]["dist_meters"] / MILE_M)
    )


def _simcore_run(bolt, cycle: str):
    spec = parse_spec(bolt)
    return simulate(Vehicle(spec), builtin_cycle(cycle), make_strategy("FR"), True)


@pytest.mark.parametrize("cycle", ["udds", "hwfet"])
def test_the_imported_bolt_lands_within_3_percent_of_fastsims_own_result(bolt, cycle):
    fsim = pytest.importorskip("fastsim")
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        veh = fsim.Vehicle.from_resource(BOLT_RESOURCE)
        fastsim = _fastsim_kwh_per_mi(fsim, veh, cycle)
    res = _simcore_run(bolt, cycle)
    simcore = res.energies_j()["battery"] / J_PER_KWH / (res.distance_m[-1] / MILE_M)
    assert simcore == pytest.approx(fastsim, rel=0.03)


def test_the_import_carries_fastsims_regen_convention(bolt):
    """FASTSim 3.1 reads its [0, 1] power-fraction curve at the signed fraction, so every
    generated watt is converted at the curve's first efficiency: the import's generating map."""
    res = _simcore_run(bolt, "udds")
    p_mech = res.motor_torque_front_nm * res.motor_speed_front_radps
    regen = p_mech < -1.0
    eta = res.electrical_power_front_w[regen] / p_mech[regen]
    assert np.allclose(eta, 0.8736113907685258, rtol=1e-9)


def test_with_fastsims_curve_mirrored_for_regen_the_two_agree(bolt, bolt_data):
    """Like with like the other way: FASTSim accepts an efficiency curve over [-1, 1]; mirrored,
    it converts regen at eta(|P| / P_max), as the import does without its generating map."""
    fsim = pytest.importorskip("fastsim")
    import warnings

    import yaml

    data = copy.deepcopy(bolt_data)
    em = data["pt_type"]["BEV"]["em"]
    curve = em["eff_interp_achieved"]["data"]
    x, y = curve["grid"][0], curve["values"]
    curve["grid"] = [[-v for v in x[::-1]][:-1] + x]
    curve["values"] = y[::-1][:-1] + y
    em.pop("eff_interp_at_max_input", None)  # derived from the curve when the vehicle loads
    symmetric = copy.deepcopy(bolt)
    for unit in symmetric["drive_units"]:
        del unit["regen_loss_model"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        veh = fsim.Vehicle.from_yaml(yaml.safe_dump(data))
        for cycle in ("udds", "hwfet"):
            fastsim = _fastsim_kwh_per_mi(fsim, veh, cycle)
            simcore = run_test(parse_spec(symmetric), cycle)["energy_kwh_per_100mi"] / 100.0
            assert simcore == pytest.approx(fastsim, rel=0.005), cycle


def test_the_command_line_prints_the_imported_document(tmp_path, capsys):
    pytest.importorskip("yaml")
    import json

    from simcore.cli import main

    assert main(["import-fastsim", str(BOLT_YAML)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert parse_spec(doc).name == "2020 Chevrolet Bolt EV"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: only a name\n")
    assert main(["import-fastsim", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pt_type is missing" in err
