"""The command line: ``python -m simcore run SPEC.json --test TEST [...] --json`` and
``python -m simcore bench [--repeats N] [--quick]`` (see :mod:`simcore.bench`) and
``python -m simcore scenario FILE [--json]`` (see :mod:`simcore.scenario`; exit 1 if it fails),
``python -m simcore validate SPEC.json LOG.csv [--json]`` (see :mod:`simcore.validation`) and
``python -m simcore import-fastsim FILE.yaml`` (prints vehicle-spec/1 JSON; see
:mod:`simcore.fastsim_import`).

Bad input exits with status 2 and one line on stderr naming the problem, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from .cycles import load_cycle_csv
from .errors import SimcoreInputError
from .procedures import ALL, ENERGY_TESTS, TESTS, run_test
from .spec import load_spec
from .strategies import STRATEGIES

EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not argparse's usage block
        raise SimcoreInputError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m simcore", description="EV powertrain simulation core")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="run a test procedure on a vehicle spec file")
    run.add_argument("spec", help="vehicle-spec/1 JSON file")
    run.add_argument("--test", required=True, help=f"one of {', '.join((*TESTS, ALL))}")
    run.add_argument("--strategy", help=f"override the spec's strategy ({', '.join(STRATEGIES)})")
    run.add_argument("--no-regen", action="store_true", help="positive torque only")
    run.add_argument("--cycle-file", help="drive-cycle CSV replacing the energy test's trace")
    run.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    bench = sub.add_parser("bench", help="time the core: strategies, UO table, reference study")
    bench.add_argument("--repeats", type=int, default=7, help="runs per median (default 7)")
    bench.add_argument("--quick", action="store_true", help="one repeat, one vehicle in the study")
    scenario = sub.add_parser("scenario", help="run a PSC scenario file (psc-scenario/1)")
    scenario.add_argument("file", help="scenario JSON file")
    scenario.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    val = sub.add_parser("validate", help="compare a vehicle spec with a logged drive (NCCP, r)")
    val.add_argument("spec", help="vehicle-spec/1 JSON file")
    val.add_argument("log", help="logged-drive CSV (time_s, speed, logged signals)")
    val.add_argument("--strategy", help=f"override the spec's strategy ({', '.join(STRATEGIES)})")
    val.add_argument("--no-regen", action="store_true", help="positive torque only")
    val.add_argument("--resample-s", type=float, help="run on a uniform step of this many s")
    val.add_argument("--overlays", action="store_true", help="include the time series")
    val.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    imp = sub.add_parser("import-fastsim", help="print a FASTSim 3 vehicle as vehicle-spec/1")
    imp.add_argument("file", help="FASTSim 3 vehicle YAML file")
    return parser


def _run(args) -> dict:
    if args.test not in (*TESTS, ALL):
        raise SimcoreInputError(
            f"--test: unknown test {args.test!r} (one of {', '.join((*TESTS, ALL))})"
        )
    if args.strategy is not None and args.strategy.upper() not in STRATEGIES:
        raise SimcoreInputError(
            f"--strategy: unknown strategy {args.strategy!r} (one of {', '.join(STRATEGIES)})"
        )
    cycle = None
    if args.cycle_file:
        if args.test not in ENERGY_TESTS:
            known = ", ".join(ENERGY_TESTS)
            raise SimcoreInputError(
                f"--cycle-file: applies to an energy test ({known}), not {args.test!r}"
            )
        cycle = load_cycle_csv(args.cycle_file)
    spec = load_spec(args.spec)
    regen = False if args.no_regen else None
    return run_test(spec, args.test, args.strategy, regen, cycle=cycle)


def _finite(obj):
    """JSON has no NaN or infinity: report them as null."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    return obj


def _print_table(out: dict, indent: str = "") -> None:
    for key, value in out.items():
        if isinstance(value, dict):
            print(f"{indent}{key}:")
            _print_table(value, indent + "  ")
        elif isinstance(value, float):
            print(f"{indent}{key:24s} {value:.4g}")
        else:
            print(f"{indent}{key:24s} {value}")


def _scenario(args) -> int:
    from .scenario_run import run_scenario

    out = run_scenario(args.file).to_dict()
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{out['scenario']}: {'passed' if out['passed'] else 'FAILED'}")
        for e in out["expectations"]:
            seen = "-" if e["observed_s"] is None else f"{e['observed_s']:.3f} s"
            verdict = "ok  " if e["passed"] else "FAIL"
            print(f"  {verdict} [{e['index']}] {e['signal']} {e['check']} {e['value']!r}: {seen}")
    return 0 if out["passed"] else 1


def _validate(args) -> int:
    from .logdata import load_log_csv
    from .validation import validate

    if args.strategy is not None and args.strategy.upper() not in STRATEGIES:
        raise SimcoreInputError(
            f"--strategy: unknown strategy {args.strategy!r} (one of {', '.join(STRATEGIES)})"
        )
    spec = load_spec(args.spec)
    log = load_log_csv(args.log)
    regen = False if args.no_regen else None
    out = validate(spec, log, args.strategy, regen, args.resample_s).to_dict(args.overlays)
    if args.json:
        print(json.dumps(out))
    else:
        _print_table({k: v for k, v in out.items() if k != "overlays"})
    return 0


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        if args.command == "bench":
            from .bench import print_bench, run_bench

            if args.repeats < 1:
                raise SimcoreInputError("--repeats: must be at least 1")
            print_bench(run_bench(args.repeats, args.quick))
            return 0
        if args.command == "scenario":
            return _scenario(args)
        if args.command == "import-fastsim":
            from .fastsim_import import load_fastsim_yaml

            print(json.dumps(load_fastsim_yaml(args.file), indent=2))
            return 0
        if args.command == "validate":
            return _validate(args)
        out = _finite(_run(args))
    except SimcoreInputError as exc:
        print(f"simcore: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.json:
        print(json.dumps(out))
    else:
        _print_table(out)
    return 0
