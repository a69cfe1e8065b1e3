"""A 200-point sweep (mass x gear ratio, 20 x 10, on UDDS) submitted over HTTP runs to the end
on two real Celery worker processes sharing the points; the sweep's progress reaches 100 and
its results table has every point."""

import json
import time
import urllib.request

import pytest
from django.contrib.auth import get_user_model

from evstudy.api.models import Token
from tests.members import join
from tests.tradestudy.jobs.celery_workers import wait_until
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Run, Sweep

pytestmark = pytest.mark.django_db(transaction=True)


def call(live_server, key, method, path, body=None):
    request = urllib.request.Request(
        f"{live_server.url}{path}",
        method=method,
        data=json.dumps(body).encode() if body is not None else None,
        headers={"Authorization": f"Token {key}", "Content-Type": "application/json"},
    )
    with urllib.request.urlopen(request, timeout=60) as response:
        return response.status, response.headers, json.loads(response.read() or b"null")


def test_it_runs_a_200_point_sweep_on_two_workers(start_worker, live_server):
    workers = [start_worker(f"sweep{i}", concurrency=1) for i in (1, 2)]
    architecture = architecture_from_spec(vehicle_document("lyriq_stock_rwd"))
    _, key = Token.objects.issue(join(get_user_model().objects.create_user("sweeper")))
    body = {
        "architecture": architecture.pk,
        "name": "mass x gear ratio",
        "parameters": [
            {"path": "body.mass_kg", "start": 2300, "stop": 3250, "num": 20},
            {"path": "drive_units[rear].gear_ratio", "start": 9.0, "stop": 13.5, "num": 10},
        ],
        "tests": ["udds"],
    }
    started = time.monotonic()
    status, headers, sweep = call(live_server, key, "POST", "/api/v1/sweeps/", body)
    assert status == 202 and sweep["points"] == 200

    def finished():
        return Sweep.objects.filter(uuid=sweep["id"], progress=100).exists()

    wait_until(
        finished,
        120,
        poll_s=0.2,
        what="the sweep",
    ) or None
    wall = time.monotonic() - started
    _, _, shown = call(live_server, key, "GET", headers["Location"])
    assert (shown["status"], shown["progress"]) == ("succeeded", 100), [w.log() for w in workers]
    assert shown["runs_by_status"]["succeeded"] == 200
    # both worker processes took points
    assert (
        len(set(Run.objects.filter(sweep__uuid=sweep["id"]).values_list("worker", flat=True))) == 2
    )
    _, _, results = call(live_server, key, "GET", shown["links"]["results"])
    assert len(results["points"]) == 200
    assert all(p["results"]["udds"]["energy_kwh_per_100mi"] > 0 for p in results["points"])
    print(f"200 points on 2 workers: {wall:.1f} s, {200 / wall:.1f} points/s")
