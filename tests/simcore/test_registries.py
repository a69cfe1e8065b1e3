"""The registries of strategies and test procedures: the one list every other list is read
from, a new entry needing no other change, and the 0-100 km/h test they made one module."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

import simcore
from simcore.errors import SimcoreInputError, SpecError
from simcore.procedures import PROCEDURES, metric_keys, names, parts_of, refusal
from simcore.spec import parse_spec
from simcore.split import Strategy
from simcore.strategies import STRATEGIES, causal_strategies, make_strategy
from simcore.units import GRAVITY_MPS2, KPH_TO_MPS

from .strategy_runs import VEHICLES_DIR

ROOT = Path(__file__).resolve().parents[2]
ARCH1 = VEHICLES_DIR / "arch1_efad_idm190_awd.json"
LYRIQ = VEHICLES_DIR / "lyriq_stock_rwd.json"


def _tables():
    spec = importlib.util.spec_from_file_location(
        "registry_tables", ROOT / "scripts/registry_tables.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_readme_tables_are_the_registries():
    tables = _tables()
    text = (ROOT / "README.md").read_text()
    assert tables.rewrite(text) == text, "run python scripts/registry_tables.py --write"
    for name in (*STRATEGIES, *PROCEDURES):
        assert f"`{name}`" in text or f"**{name}**" in text


def test_every_entry_has_a_label_and_a_description_and_figures_have_units_and_directions():
    for entry in (*STRATEGIES.entries(), *PROCEDURES.entries()):
        assert entry.name and entry.label and entry.description, entry
    for proc in PROCEDURES.entries():
        keys = [f.key for f in proc.figures]
        assert len(keys) == len(set(keys)), proc.name
        assert any(f.headline for f in proc.figures), proc.name
        for fig in proc.figures:
            assert fig.better in ("lower", "higher", ""), fig
            assert 0 <= fig.decimals <= 3, fig


def test_all_is_every_single_test_and_composites_name_their_parts():
    assert parts_of("all") == names("performance") + names("energy")
    for proc in PROCEDURES.entries():
        if proc.kind == "composite":
            assert proc.parts and all(p in PROCEDURES for p in proc.parts)
    assert "t0_100_kmh_s" in metric_keys() and "ivm60_s" in metric_keys()


def test_the_non_causal_strategy_is_refused_on_every_performance_test():
    for test in (*names("performance"), "all"):
        assert refusal("GO", test) and "energy cycles only" in refusal("GO", test)
        with pytest.raises(SimcoreInputError, match="energy cycles only"):
            simcore.run_test(simcore.load_spec(ARCH1), test, strategy="GO")
    for test in (*names("energy"), "range"):
        assert refusal("GO", test) is None
    assert all(refusal(s, "ivm60") is None for s in causal_strategies())
    assert "GO" not in causal_strategies()


class _Half(Strategy):
    """A strategy that only a test registers: half the total on each axle."""

    name = "HALF"
    label = "Half and half"
    description = "Each axle takes half of the total."

    def split_drive(self, total, lim, ctx):
        return 0.5 * total, 0.5 * total

    split_regen = split_drive


def test_a_registered_strategy_is_known_to_the_spec_and_runs(monkeypatch):
    document = simcore.load_spec(ARCH1).document
    document["controller"]["strategy"] = "HALF"
    with pytest.raises(SpecError, match="controller.strategy"):
        parse_spec(document)
    monkeypatch.setitem(STRATEGIES._items, "HALF", _Half)
    spec = parse_spec(document)
    assert isinstance(make_strategy("half"), _Half)
    half = simcore.run_test(spec, "udds")
    fr = simcore.run_test(spec, "udds", strategy="FR")
    assert half["strategy"] == "HALF"
    # a different split of the same trace: the same distance, a different energy
    assert half["distance_mi"] == pytest.approx(fr["distance_mi"], rel=1e-9)
    assert half["energy_kwh_per_100mi"] != pytest.approx(fr["energy_kwh_per_100mi"], rel=1e-6)


def test_zero_to_100_kmh_holds_the_physics_and_orders_with_ivm60():
    for path in (ARCH1, LYRIQ):
        spec = simcore.load_spec(path)
        out = simcore.run_test(spec, "0-100")
        ivm = simcore.run_test(spec, "ivm60")
        t = out["t0_100_kmh_s"]
        # no faster than the tyres allow at mu = 1 on every wheel, and slower than IVM-60:
        # 100 km/h is above 60 mph and 0-100 includes the first foot
        assert t > 100 * KPH_TO_MPS / (1.0 * GRAVITY_MPS2)
        assert t > ivm["ivm60_s"]
        # the units' envelope (or adhesion) bounds the launch: the pedal is full throughout
        assert out["active_limits"]["none"] < 0.05
    # 300 kg more: slower, by about the mass ratio where the envelope bounds the launch
    document = simcore.load_spec(LYRIQ).document
    base = simcore.run_test(parse_spec(document), "0-100")["t0_100_kmh_s"]
    document["body"]["mass_kg"] += 300
    heavy = simcore.run_test(parse_spec(document), "0-100")["t0_100_kmh_s"]
    assert 1.0 < heavy / base < (document["body"]["mass_kg"]) / (document["body"]["mass_kg"] - 300)
