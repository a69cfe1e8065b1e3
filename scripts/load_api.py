#!/usr/bin/env python3
"""Load test of the REST API on this machine: concurrent run submissions and result reads.

    python scripts/load_api.py --token KEY [--url http://127.0.0.1:8000] [--submissions 200]
        [--reads 1000] [--concurrency 16] [--test udds] [--time-limit 120] [--no-wait]

Sends N run submissions (POST /api/v1/runs/) and then M reads of those runs
(GET /api/v1/runs/<id>/), each phase from a pool of concurrent connections, and reports
throughput and p50/p95/p99 latency per phase; then (unless --no-wait) waits for the workers to
finish the runs and reports the runs per second they sustained (runs / (last finish - first
start)). Only a server on localhost is accepted, counts and time are bounded, and the script
uses the standard library only. The last line of output is one JSON object.
"""

from __future__ import annotations

import argparse
import http.client
import json
import math
import os
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from datetime import datetime
from urllib.parse import urlsplit

LOCAL_HOSTS = {"localhost", "127.0.0.1", "::1"}
MAX_SUBMISSIONS = 5000
MAX_READS = 20000
MAX_CONCURRENCY = 64
MAX_TIME_S = 600


def percentile(values: list[float], q: float) -> float | None:
    """Nearest-rank percentile (q in 0-100)."""
    if not values:
        return None
    ordered = sorted(values)
    return ordered[max(0, math.ceil(q / 100 * len(ordered)) - 1)]


class Client:
    """One keep-alive HTTP connection per thread."""

    def __init__(self, host: str, port: int, token: str):
        self.host, self.port = host, port
        self.headers = {"Authorization": f"Token {token}", "Content-Type": "application/json"}
        self.local = threading.local()

    def request(self, method: str, path: str, body: dict | None = None, headers=None):
        conn = getattr(self.local, "conn", None)
        if conn is None:
            conn = self.local.conn = http.client.HTTPConnection(self.host, self.port, timeout=30)
        data = json.dumps(body).encode() if body is not None else None
        try:
            conn.request(method, path, body=data, headers={**self.headers, **(headers or {})})
            response = conn.getresponse()
            payload = response.read()
        except (OSError, http.client.HTTPException):
            conn.close()
            self.local.conn = None
            raise
        return response.status, response.getheader("Location"), payload


def timed_phase(name, count, concurrency, deadline, work):
    """Run ``work(i)`` count times on ``concurrency`` threads; latency per call, in ms."""
    latencies: list[float] = []
    errors: list[str] = []
    lock = threading.Lock()

    def one(i):
        if time.monotonic() > deadline:
            with lock:
                errors.append("time limit reached")
            return
        started = time.perf_counter()
        try:
            ok, detail = work(i)
        except Exception as exc:  # a refused connection is a result to report, not a crash
            ok, detail = False, f"{type(exc).__name__}: {exc}"
        elapsed = (time.perf_counter() - started) * 1000
        with lock:
            if ok:
                latencies.append(elapsed)
            else:
                errors.append(detail)

    started = time.perf_counter()
    with ThreadPoolExecutor(max_workers=concurrency) as pool:
        list(pool.map(one, range(count)))
    wall = time.perf_counter() - started
    return {
        "phase": name,
        "requests": count,
        "ok": len(latencies),
        "errors": len(errors),
        "first_error": errors[0] if errors else None,
        "wall_s": round(wall, 3),
        "throughput_per_s": round(len(latencies) / wall, 1) if wall > 0 else None,
        "p50_ms": _round(percentile(latencies, 50)),
        "p95_ms": _round(percentile(latencies, 95)),
        "p99_ms": _round(percentile(latencies, 99)),
    }


def _round(value):
    return None if value is None else round(value, 1)


def _time(text: str) -> float:
    return datetime.fromisoformat(text.replace("Z", "+00:00")).timestamp()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", default="http://127.0.0.1:8000")
    parser.add_argument("--token", default=os.environ.get("EVSTUDY_TOKEN"))
    parser.add_argument("--submissions", type=int, default=200)
    parser.add_argument("--reads", type=int, default=1000)
    parser.add_argument("--concurrency", type=int, default=16)
    parser.add_argument("--test", default="udds")
    parser.add_argument("--strategy", default="FR")
    parser.add_argument("--architecture", type=int, help="default: the first one listed")
    parser.add_argument("--time-limit", type=float, default=120.0, help="seconds, all phases")
    parser.add_argument("--no-wait", action="store_true", help="do not wait for the workers")
    args = parser.parse_args(argv)

    url = urlsplit(args.url)
    if url.scheme != "http" or url.hostname not in LOCAL_HOSTS:
        parser.error("--url must be http:// on localhost, 127.0.0.1 or [::1]")
    if not args.token:
        parser.error("--token (or EVSTUDY_TOKEN) is required")
    for name, value, bound in (
        ("--submissions", args.submissions, MAX_SUBMISSIONS),
        ("--reads", args.reads, MAX_READS),
        ("--concurrency", args.concurrency, MAX_CONCURRENCY),
        ("--time-limit", args.time_limit, MAX_TIME_S),
    ):
        if not 0 < value <= bound:
            parser.error(f"{name} must be within 1-{bound}")
    deadline = time.monotonic() + args.time_limit
    client = Client(url.hostname, url.port or 80, args.token)

    architecture = args.architecture
    if architecture is None:
        status, _, payload = client.request("GET", "/api/v1/architectures/?page_size=1")
        if status != 200:
            print(f"cannot list architectures: HTTP {status} {payload[:200]!r}", file=sys.stderr)
            return 2
        results = json.loads(payload)["results"]
        if not results:
            print("no architecture: run manage.py load_reference_data", file=sys.stderr)
            return 2
        architecture = results[0]["id"]

    run_paths: list[str] = []
    paths_lock = threading.Lock()
    body = {"architecture": architecture, "test": args.test, "strategy": args.strategy}

    def submit(i):
        status, location, payload = client.request("POST", "/api/v1/runs/", body)
        if status != 202 or not location:
            return False, f"HTTP {status} {payload[:200]!r}"
        with paths_lock:
            run_paths.append(location)
        return True, ""

    def read(i):
        status, _, payload = client.request("GET", run_paths[i % len(run_paths)])
        return status == 200, f"HTTP {status}"

    report = {"url": args.url, "test": args.test, "concurrency": args.concurrency}
    report["submit"] = timed_phase("submit", args.submissions, args.concurrency, deadline, submit)
    if run_paths:
        report["read"] = timed_phase("read", args.reads, args.concurrency, deadline, read)

    if not args.no_wait and run_paths:
        runs = []
        while time.monotonic() < deadline:
            runs = [json.loads(client.request("GET", path)[2]) for path in run_paths]
            if all(r["status"] in ("succeeded", "failed") for r in runs):
                break
            time.sleep(0.5)
        done = [r for r in runs if r["status"] in ("succeeded", "failed")]
        workers = {"runs": len(run_paths), "finished": len(done)}
        workers["failed"] = sum(r["status"] == "failed" for r in done)
        if done:
            span = max(_time(r["finished_at"]) for r in done) - min(
                _time(r["started_at"]) for r in done
            )
            workers["span_s"] = round(span, 2)
            workers["runs_per_s"] = round(len(done) / span, 2) if span > 0 else None
        report["workers"] = workers

    for phase in ("submit", "read"):
        if phase in report:
            p = report[phase]
            print(
                f"{phase:>6}: {p['ok']}/{p['requests']} ok, {p['throughput_per_s']} req/s, "
                f"p50 {p['p50_ms']} ms, p95 {p['p95_ms']} ms, p99 {p['p99_ms']} ms"
                + (f", first error: {p['first_error']}" if p["first_error"] else "")
            )
    if "workers" in report:
        w = report["workers"]
        print(
            f"workers: {w['finished']}/{w['runs']} finished ({w['failed']} failed) "
            f"in {w.get('span_s')} s: {w.get('runs_per_s')} runs/s"
        )
    print(json.dumps(report))
    return 0 if report["submit"]["errors"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
