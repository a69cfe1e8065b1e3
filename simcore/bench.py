"""``python -m simcore bench``: how long the core takes, on one core.

Measured (medians of repeated runs, wall time, in this process):

- every strategy on UDDS and HWFET for architecture 1 (fixtures/vehicles/arch1_efad_idm190_awd.json,
  the spec's regen setting), each run as the command line does it (strategy set-up, GO's
  whole-cycle plan, the engine, the energy figures); the UO table is already cached, as it is
  for every run after the first with the same drive units;
- the UO table build, uncached;
- the full reference study: the five reference vehicles in fixtures/vehicles x all strategies x
  regen on/off x UDDS + HWFET, plus ivm60, 50-70 and braking per vehicle (the spec's strategy and
  regen), one pass with the in-memory caches (UO tables, GO solvers) emptied first;
- FASTSim 3's own "2020 Chevrolet Bolt EV" on UDDS, if ``fastsim`` is importable (the optional
  ``bench`` extra); otherwise null.

The process is pinned to one CPU where the platform allows it. The table comes first, the last
line is one JSON object (the README)::

    {"udds_ms": {"FR": ..., ...}, "hwfet_ms": {...}, "uo_table_build_s": ...,
     "reference_study_s": ..., "fastsim_bolt_udds_ms": ... or null, "fr_udds_over_fastsim": ...}
"""

from __future__ import annotations

import contextlib
import json
import os
import statistics
import time
from pathlib import Path

from . import optimal
from .cycles import builtin_cycle
from .procedures import PERFORMANCE_TESTS, energy_cycle, run_test
from .spec import load_spec
from .strategies import STRATEGIES, global_optimum
from .vehicle import Vehicle

VEHICLES_DIR = Path(__file__).resolve().parent.parent / "fixtures" / "vehicles"
ARCH1 = "arch1_efad_idm190_awd.json"
BENCH_CYCLES = ("udds", "hwfet")
DEFAULT_REPEATS = 7
FASTSIM_BOLT_RESOURCES = ("2020 Chevrolet Bolt EV.yaml", "2020 Chevrolet Bolt EV thrml.yaml")


def _pin_to_one_core() -> None:
    # sched_setaffinity is Linux-only; elsewhere the run is left where the OS puts it
    with contextlib.suppress(AttributeError, OSError):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


def _median_s(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        fn()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def time_strategies(repeats: int = DEFAULT_REPEATS, strategies=STRATEGIES) -> dict:
    """Median ms per run of each strategy on UDDS and HWFET, architecture 1."""
    spec = load_spec(VEHICLES_DIR / ARCH1)
    vehicle = Vehicle(spec)
    regen = spec.controller["regen"]
    out = {}
    for name in BENCH_CYCLES:
        cycle = builtin_cycle(name)
        row = {}
        for strategy in strategies:
            energy_cycle(vehicle, strategy, regen, cycle)  # warm: caches, first-call imports
            row[strategy] = 1e3 * _median_s(
                lambda s=strategy, c=cycle: energy_cycle(vehicle, s, regen, c), repeats
            )
        out[f"{name}_ms"] = row
    return out


def time_uo_table(repeats: int = DEFAULT_REPEATS) -> float:
    vehicle = Vehicle(load_spec(VEHICLES_DIR / ARCH1))
    return _median_s(lambda: optimal.build_uo_table(vehicle, use_cache=False), repeats)


def reference_study(vehicle_files=None, strategies=STRATEGIES) -> float:
    """Wall time (s) of one pass of the reference study, caches emptied first."""
    files = vehicle_files or sorted(VEHICLES_DIR.glob("*.json"))
    optimal._CACHE.clear()
    global_optimum._GO_SOLVERS.clear()
    started = time.perf_counter()
    for path in files:
        spec = load_spec(path)
        for strategy in strategies:
            for regen in (True, False):
                for cycle in BENCH_CYCLES:
                    run_test(spec, cycle, strategy, regen)
        for test in PERFORMANCE_TESTS:
            run_test(spec, test)
    return time.perf_counter() - started


def time_fastsim_bolt_udds(repeats: int = DEFAULT_REPEATS):
    """Median ms of FASTSim 3's 2020 Chevrolet Bolt EV on UDDS, or None without fastsim."""
    try:
        import fastsim as fsim
    except ImportError:
        return None
    try:
        # FASTSim 3.1 ships the Bolt with its thermal model; earlier builds without it
        names = {str(p) for p in fsim.Vehicle.list_resources()}
        bolt = next(n for n in FASTSIM_BOLT_RESOURCES if n in names)
        veh = fsim.Vehicle.from_resource(bolt)
        cyc = fsim.Cycle.from_resource("udds.csv")

        def run():
            fsim.SimDrive(veh, cyc).walk()

        run()
        return 1e3 * _median_s(run, repeats)
    except Exception:  # no Bolt or an API other than FASTSim 3's: report it as unavailable
        return None


def run_bench(repeats: int = DEFAULT_REPEATS, quick: bool = False) -> dict:
    """All the figures of the bench line. ``quick``: one repeat, one vehicle in the study (for a
    smoke test of the output's shape)."""
    _pin_to_one_core()
    if quick:
        repeats = 1
    out = time_strategies(repeats)
    out["uo_table_build_s"] = time_uo_table(repeats)
    files = [VEHICLES_DIR / ARCH1] if quick else None
    out["reference_study_s"] = reference_study(files)
    fastsim_ms = time_fastsim_bolt_udds(repeats)
    out["fastsim_bolt_udds_ms"] = fastsim_ms
    out["fr_udds_over_fastsim"] = out["udds_ms"]["FR"] / fastsim_ms if fastsim_ms else None
    return out


def print_bench(out: dict) -> None:
    """The table, then the JSON line last."""
    names = list(out["udds_ms"])
    print(f"{'strategy':10s}{'UDDS ms':>10s}{'HWFET ms':>10s}")
    for s in names:
        print(f"{s:10s}{out['udds_ms'][s]:10.2f}{out['hwfet_ms'][s]:10.2f}")
    print(f"{'UO table build':24s}{out['uo_table_build_s']:10.4f} s")
    print(f"{'reference study':24s}{out['reference_study_s']:10.2f} s")
    fs = out["fastsim_bolt_udds_ms"]
    fastsim = "n/a (fastsim not installed)" if fs is None else f"{fs:.2f} ms"
    print(f"{'FASTSim Bolt UDDS':24s}{fastsim}")
    print(json.dumps(out))
