"""Server time of every page with the data in the database (load_reference_data and
run_reference_study first): each page is requested through Django's test client as a
signed-in user, a few times, and the median and maximum milliseconds are printed.

    DATABASE_URL=... .venv/bin/python scripts/page_times.py [--repeats 5] [--limit-ms 300]

Exits 1 when a page answers with an error status or its median is over the limit. The first
request of each page is a warm-up (template compilation, first queries) and is not counted.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
os.environ.setdefault("DJANGO_SETTINGS_MODULE", "evstudy.settings")


def pages() -> list[tuple[str, str]]:
    from requirements_db.models import Requirement
    from tradestudy.models import (
        Architecture,
        CalibrationJob,
        RiskMatrix,
        Run,
        Study,
        Sweep,
        TradeOffMatrix,
        ValidationRun,
    )

    names = ["Architecture 1", "Architecture 2", "Architecture 3"]
    chosen = [a for a in Architecture.objects.order_by("name") if a.name.startswith(tuple(names))]
    chosen = chosen[:3] or list(Architecture.objects.order_by("name")[:3])
    compare = "&".join(f"architectures={a.pk}" for a in chosen)
    five = "&".join(f"architectures={a.pk}" for a in Architecture.objects.order_by("name")[:5])
    study = Study.objects.order_by("created_at").first()
    biggest = max(Study.objects.all(), key=lambda s: s.runs.count(), default=None)
    run = Run.objects.filter(status="succeeded", test="udds").first()
    out = [
        ("home", "/"),
        ("compare (3 architectures)", f"/architectures/compare/?{compare}"),
        ("compare (5 architectures)", f"/architectures/compare/?{five}"),
        ("new architecture", "/architectures/new/"),
        ("study list", "/studies/"),
        ("new study", "/studies/new/"),
        ("requirements dashboard", "/requirements/"),
        ("requirements filtered", "/requirements/?category=safety&status=verified&q=power"),
        ("traceability matrix", "/requirements/matrix/"),
        ("risk list", "/risk/"),
        ("validation list", "/validations/"),
        ("new validation", "/validations/new/"),
        ("sweep list", "/sweeps/"),
        ("new sweep", "/sweeps/new/"),
        ("calibration list", "/calibrations/"),
        ("new calibration", "/calibrations/new/"),
    ]
    for sweep in Sweep.objects.order_by("-points")[:1]:
        out.append((f"sweep page ({sweep.points} points)", f"/sweeps/{sweep.uuid}/"))
    for job in ValidationRun.objects.filter(status="succeeded")[:1]:
        out.append(("validation page", f"/validations/{job.pk}/"))
    for job in CalibrationJob.objects.filter(status="succeeded")[:1]:
        out.append(("calibration page", f"/calibrations/{job.pk}/"))
    if study is not None:
        out.append(("study page", f"/studies/{study.uuid}/"))
    if biggest is not None and biggest != study:
        out.append((f"study page ({biggest.runs.count()} runs)", f"/studies/{biggest.uuid}/"))
    if run is not None:
        out.append(("run page", f"/runs/{run.pk}/"))
    for identifier in ("PSC-PERF-001", "PSC-PM-001", "PSC-PM-000"):
        requirement = Requirement.objects.filter(identifier=identifier).first()
        if requirement is not None:
            out.append((f"requirement {identifier}", f"/requirements/{requirement.pk}/"))
    for matrix in RiskMatrix.objects.all()[:1]:
        out.append(("risk matrix", f"/risk/{matrix.pk}/"))
    for matrix in TradeOffMatrix.objects.all()[:1]:
        out.append(("trade-off matrix", f"/trade-off/{matrix.pk}/"))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--limit-ms", type=float, default=300.0)
    args = parser.parse_args()

    import django

    django.setup()
    from django.contrib.auth import get_user_model
    from django.test import Client
    from django.test.utils import setup_test_environment

    setup_test_environment()  # lets the test client run against the configured database
    from evstudy.projects.models import Membership, default_project

    user, _ = get_user_model().objects.get_or_create(username="page-times")
    # the reference data is in the default project: a viewer sees every page of it
    Membership.objects.get_or_create(
        project=default_project(), user=user, defaults={"role": "viewer"}
    )
    client = Client()
    client.force_login(user)
    rows, bad = [], 0
    for label, url in pages():
        client.get(url)
        times, status, size = [], 0, 0
        for _ in range(args.repeats):
            start = time.perf_counter()
            response = client.get(url)
            times.append((time.perf_counter() - start) * 1000.0)
            status, size = response.status_code, len(response.content)
        median = statistics.median(times)
        over = status != 200 or median > args.limit_ms
        bad += over
        rows.append((label, url, status, size, median, max(times), over))
    width = max(len(r[0]) for r in rows)
    print(f"{'page':<{width}}  status  kB     median ms  max ms")
    for label, _url, status, size, median, worst, over in rows:
        flag = "  OVER" if over else ""
        print(
            f"{label:<{width}}  {status:>6}  {size / 1024:5.0f}  {median:9.1f}  {worst:6.1f}{flag}"
        )
    print(f"limit {args.limit_ms:g} ms (median of {args.repeats}); {bad} page(s) over or failing")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
