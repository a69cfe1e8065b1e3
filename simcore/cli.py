"""The command line: ``python -m simcore run SPEC.json --test TEST [...] --json`` and
``python -m simcore bench [--repeats N] [--quick]`` (see :mod:`simcore.bench`) and
``python -m simcore scenario FILE [--json]`` (see :mod:`simcore.scenario`; exit 1 if it fails).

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
from .spec import STRATEGIES, load_spec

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
    from .scenario import run_scenario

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
        out = _finite(_run(args))
    except SimcoreInputError as exc:
        print(f"simcore: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.json:
        print(json.dumps(out))
    else:
        _print_table(out)
    return 0
