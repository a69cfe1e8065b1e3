#!/usr/bin/env python3
"""Benchmark of a parameter sweep fanned out over real Celery workers on this machine.

    DATABASE_URL=postgres://... REDIS_URL=redis://... python scripts/sweep_bench.py
        [--workers 2] [--concurrency 1] [--mass-points 20] [--gear-points 10] [--test udds]
        [--timeout 600] [--keep]

Starts ``--workers`` worker processes (``celery -A evstudy worker -Q simulations``, each with
``--concurrency`` pool processes), defines a mass x rear gear ratio sweep of the stock LYRIQ
(fixtures/vehicles/lyriq_stock_rwd.json, loaded if missing) with one run per point, submits it
as one Celery group and waits for the sweep to finish. Reports the wall time from submission to
the last point finished, the points per second, the mean simulation time per run and how the
points were shared between the workers; the last line is one JSON object. The sweep and its
runs are deleted afterwards unless ``--keep``. Run it on a broker no other worker consumes.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("DJANGO_SETTINGS_MODULE", "evstudy.settings")
MAX_POINTS = 5000


def start_workers(count: int, concurrency: int, log_dir: Path) -> list[subprocess.Popen]:
    celery = str(Path(sys.executable).with_name("celery"))
    workers = []
    for i in range(count):
        log = (log_dir / f"bench{i + 1}.log").open("wb")
        workers.append(
            subprocess.Popen(
                [
                    celery,
                    "-A",
                    "evstudy",
                    "worker",
                    "-Q",
                    "simulations",
                    "-c",
                    str(concurrency),
                    "--pool",
                    "prefork",
                    "-n",
                    f"bench{i + 1}@%h",
                    "--without-gossip",
                    "--without-mingle",
                    "-l",
                    "warning",
                ],
                cwd=ROOT,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        )
    return workers


def wait_ready(timeout_s: float = 60.0) -> int:
    """Wait until the workers answer a ping; how many did."""
    from evstudy import celery_app

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        replies = celery_app.control.ping(timeout=1.0) or []
        if replies:
            return len(replies)
        time.sleep(0.5)
    raise SystemExit("the workers did not start (see their logs)")


def stop_workers(workers: list[subprocess.Popen]) -> None:
    for process in workers:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGTERM)
    for process in workers:
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--concurrency", type=int, default=1, help="pool processes per worker")
    parser.add_argument("--mass-points", type=int, default=20)
    parser.add_argument("--gear-points", type=int, default=10)
    parser.add_argument("--test", default="udds")
    parser.add_argument("--timeout", type=float, default=600.0)
    parser.add_argument("--keep", action="store_true", help="keep the sweep and its runs")
    args = parser.parse_args()
    if not os.environ.get("REDIS_URL"):
        parser.error("REDIS_URL must name the Redis the workers use")
    points = args.mass_points * args.gear_points
    if not 1 <= points <= MAX_POINTS or not 1 <= args.workers <= 16:
        parser.error(f"1-{MAX_POINTS} points and 1-16 workers")

    import django

    django.setup()
    from django.db import connection, transaction

    from tradestudy.architectures.services import load_architecture_file
    from tradestudy.choices import RunStatus
    from tradestudy.models import Architecture, Run, Sweep
    from tradestudy.sweeps.services import define_sweep, submit_sweep

    if connection.vendor == "sqlite":
        parser.error("the workers need a server database: set DATABASE_URL to PostgreSQL")
    path = ROOT / "fixtures" / "vehicles" / "lyriq_stock_rwd.json"
    name = json.loads(path.read_text())["name"]
    architecture = Architecture.objects.filter(name=name).first()
    if architecture is None:
        architecture, _ = load_architecture_file(path)

    log_dir = Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    workers = start_workers(args.workers, args.concurrency, log_dir)
    sweep = None
    try:
        answering = wait_ready()
        with transaction.atomic():
            sweep = define_sweep(
                architecture,
                [
                    {"path": "body.mass_kg", "start": 2300, "stop": 3250, "num": args.mass_points},
                    {
                        "path": "drive_units[rear].gear_ratio",
                        "start": 9.0,
                        "stop": 13.5,
                        "num": args.gear_points,
                    },
                ],
                [args.test],
                name=f"sweep bench {time.strftime('%Y-%m-%d %H:%M:%S')} {os.getpid()}",
            )
            submit_sweep(sweep)
        deadline = time.monotonic() + args.timeout
        while time.monotonic() < deadline:
            sweep.refresh_from_db()
            if sweep.finished_at is not None:
                break
            time.sleep(0.2)
        else:
            raise SystemExit(f"the sweep did not finish within {args.timeout:g} s")
        runs = Run.objects.filter(sweep=sweep)
        failed = runs.filter(status=RunStatus.FAILED).count()
        shares = Counter(runs.values_list("worker", flat=True))
        simulated = [r["results"]["wall_time_s"] for r in runs.values("results") if r["results"]]
        wall = sweep.wall_time_s
        report = {
            "points": points,
            "test": args.test,
            "workers": args.workers,
            "concurrency": args.concurrency,
            "workers_answering": answering,
            "wall_time_s": round(wall, 3),
            "points_per_s": round(points / wall, 2),
            "mean_simulation_s": round(sum(simulated) / len(simulated), 4) if simulated else None,
            "failed": failed,
            "points_per_process": sorted(shares.values(), reverse=True),
        }
        print(
            f"{points} points ({args.test}) on {args.workers} worker(s) x {args.concurrency}: "
            f"{wall:.2f} s, {points / wall:.1f} points/s, {failed} failed"
        )
        print(json.dumps(report))
    finally:
        stop_workers(workers)
        if sweep is not None and not args.keep:
            Sweep.objects.filter(pk=sweep.pk).delete()
    return 0


if __name__ == "__main__":
    sys.exit(main())
