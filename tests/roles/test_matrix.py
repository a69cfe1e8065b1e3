"""Every endpoint of /api/v1/ with each of four users: the owner, an editor and a viewer of
project P, and an outsider who is an editor of project Q only.

- viewer: reads everything of P; editor: also writes and submits; owner: also manages P and its
  members. A job or a piece of evidence is deleted by its creator (P's editor made them all
  here) or an owner.
- outsider: P is invisible: lists leave P's objects out, P's objects answer 404, a reference to
  one of them in a body answers 400 ("does not exist"), a write into P answers 400 on
  ``project``.
- a refused request writes nothing; a 403 names the role needed and the project.

The table is keyed by (URL name, method); a route of the router without a row fails
test_every_route_is_in_the_table.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import urlencode

import pytest
from django.core.files.uploadedfile import SimpleUploadedFile
from django.urls import reverse

from evstudy.api.urls import router
from evstudy.projects.access import describe
from requirements_db import interchange

from .conftest import (
    CYCLE_CSV,
    LOG_CSV,
    ROLES,
    TEST_LOG_CSV,
    World,
    key_of,
    row_counts,
    row_of,
)

BOLT = Path(__file__).resolve().parents[2] / "fixtures" / "fastsim" / "2020_chevrolet_bolt_ev.yaml"

# What each of (owner, editor, viewer, outsider) gets
LIST = dict(owner=200, editor=200, viewer=200, outsider=200)
READ = dict(owner=200, editor=200, viewer=200, outsider=404)
CREATE = dict(owner=201, editor=201, viewer=403, outsider=400)
SUBMIT = dict(owner=202, editor=202, viewer=403, outsider=400)
CHANGE = dict(owner=200, editor=200, viewer=403, outsider=404)
DELETE = dict(owner=204, editor=204, viewer=403, outsider=404)
IMPORT = dict(owner=200, editor=200, viewer=403, outsider=400)
EXPORT = dict(owner=200, editor=200, viewer=200, outsider=400)
MANAGE = dict(owner=200, editor=403, viewer=403, outsider=404)
MANAGE_DELETE = dict(owner=204, editor=403, viewer=403, outsider=404)
ADD_MEMBER = dict(owner=201, editor=403, viewer=403, outsider=400)
ANYONE_CREATES = dict(owner=201, editor=201, viewer=201, outsider=201)


@dataclass(frozen=True)
class Endpoint:
    """One (route, method) and what each role gets from it."""

    name: str  # the URL name, e.g. "run-results"
    method: str
    expect: dict[str, int]
    target: str | None = None  # the object of P a detail URL is about
    body: Callable[[World], dict] | None = None
    query: Callable[[World], dict] | None = None
    multipart: bool = False
    ref: str = "project"  # the field an outsider's 400 names
    needs: str = "editor"  # the role a 403 names
    listed: str | None = None  # the object of P a list shows members and hides from outsiders
    setup: tuple[str, ...] = ()  # objects of P made before the request
    check: Callable[[World, str, Any], None] | None = None

    def __str__(self) -> str:
        return f"{self.method} {self.name}"

    def url(self, world: World) -> str:
        args = [key_of(world.get(self.target))] if self.target else []
        url = reverse(f"api:{self.name}", args=args)
        if self.query:
            url = f"{url}?{urlencode(self.query(world))}"
        return url


def pk(name: str) -> Callable[[World], Any]:
    return lambda w: w.get(name).pk


def upload(name: str, content: bytes) -> SimpleUploadedFile:
    return SimpleUploadedFile(name, content)


def list_and_read(base: str, target: str, *actions: str) -> list:
    """GET of the list (P's object shown to members only), the detail and read-only actions."""
    return [
        Endpoint(f"{base}-list", "GET", LIST, listed=target),
        Endpoint(f"{base}-detail", "GET", READ, target=target),
        *(Endpoint(f"{base}-{action}", "GET", READ, target=target) for action in actions),
    ]


def crud(
    base: str,
    target: str,
    create: Callable[[World], dict],
    patch: dict,
    put: Callable[[World], dict],
    *,
    ref: str = "project",
) -> list:
    """POST to the list, PATCH, PUT and DELETE of the detail."""
    return [
        Endpoint(f"{base}-list", "POST", CREATE, body=create, ref=ref),
        Endpoint(f"{base}-detail", "PATCH", CHANGE, target=target, body=lambda w: patch),
        Endpoint(f"{base}-detail", "PUT", CHANGE, target=target, body=put),
        Endpoint(f"{base}-detail", "DELETE", DELETE, target=target),
    ]


def spec_document(name: str) -> Callable[[World], dict]:
    def document(w: World) -> dict:
        spec = w.get("architecture").to_spec()
        spec["name"] = name
        spec["body"]["mass_kg"] = 2222.0
        return spec

    return document


def import_csv() -> bytes:
    rows = interchange.csv_rows(
        {
            "requirements": [
                {
                    "identifier": "PSC-IMP-1",
                    "parent": "",
                    "title": "Imported",
                    "text": "an imported requirement",
                    "category": "performance",
                    "verification_method": "test",
                    "vmodel_level": "MIL",
                }
            ]
        }
    )
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(interchange.CSV_COLUMNS)
    writer.writerows(rows)
    return out.getvalue().encode()


def counts_only_p_for_members(w: World, role: str, response) -> None:
    total = sum(response.json().values())
    assert total == (0 if role == "outsider" else 1), response.json()


def exports_p(w: World, role: str, response) -> None:
    if response.status_code == 200:
        identifiers = [r["identifier"] for r in response.json()["requirements"]]
        assert identifiers == ["PSC-P-1"]


def root_lists_routes(w: World, role: str, response) -> None:
    assert "runs" in response.json()


ENDPOINTS: list[Endpoint] = [
    Endpoint("api-root", "GET", LIST, check=root_lists_routes),
    # ---- projects and members
    Endpoint("project-list", "GET", LIST, listed="project"),
    Endpoint("project-list", "POST", ANYONE_CREATES, body=lambda w: {"name": "New project"}),
    Endpoint("project-detail", "GET", READ, target="project"),
    Endpoint(
        "project-detail",
        "PATCH",
        MANAGE,
        target="project",
        body=lambda w: {"description": "renamed"},
        needs="owner",
    ),
    Endpoint(
        "project-detail",
        "PUT",
        MANAGE,
        target="project",
        body=lambda w: {"name": "Powertrain P2", "description": "d"},
        needs="owner",
    ),
    Endpoint("project-detail", "DELETE", MANAGE_DELETE, target="project", needs="owner"),
    Endpoint("membership-list", "GET", LIST, listed="membership"),
    Endpoint(
        "membership-list",
        "POST",
        ADD_MEMBER,
        body=lambda w: {"project": w.p.pk, "user": w.user("newcomer").username, "role": "viewer"},
        needs="owner",
    ),
    Endpoint("membership-detail", "GET", READ, target="membership"),
    Endpoint(
        "membership-detail",
        "PATCH",
        MANAGE,
        target="membership",
        body=lambda w: {"role": "editor"},
        needs="owner",
    ),
    Endpoint(
        "membership-detail",
        "PUT",
        MANAGE,
        target="membership",
        body=lambda w: {"project": w.p.pk, "user": "member", "role": "editor"},
        needs="owner",
    ),
    Endpoint("membership-detail", "DELETE", MANAGE_DELETE, target="membership", needs="owner"),
    # ---- library
    *list_and_read("driveunit", "drive_unit"),
    *crud(
        "driveunit",
        "drive_unit",
        lambda w: {"name": "DU new", "peak_power_kw": 100, "project": w.p.pk},
        {"gear_ratio": 9.5},
        lambda w: {"name": "DU P2", "peak_power_kw": 60, "project": w.p.pk},
    ),
    *list_and_read("vehiclebody", "body"),
    *crud(
        "vehiclebody",
        "body",
        lambda w: {
            "name": "Body new",
            "mass_kg": 1900,
            "drag_coefficient": 0.3,
            "frontal_area_m2": 2.5,
            "rolling_resistance_coefficient": 0.009,
            "project": w.p.pk,
        },
        {"mass_kg": 2100.0},
        lambda w: {"name": "Body P2", "mass_kg": 2050, "project": w.p.pk},
    ),
    *list_and_read("battery", "battery"),
    *crud(
        "battery",
        "battery",
        lambda w: {"name": "Pack new", "capacity_kwh": 90, "project": w.p.pk},
        {"capacity_kwh": 80.0},
        lambda w: {"name": "Pack P2", "capacity_kwh": 85, "project": w.p.pk},
    ),
    *list_and_read("drivecycle", "cycle"),
    *crud(
        "drivecycle",
        "cycle",
        lambda w: {"name": "Cycle new", "time_s": [0, 1], "speed_mps": [0, 1], "project": w.p.pk},
        {"description": "a ramp"},
        lambda w: {"name": "Cycle P2", "time_s": [0, 1], "speed_mps": [0, 2], "project": w.p.pk},
    ),
    Endpoint(
        "drivecycle-upload",
        "POST",
        CREATE,
        multipart=True,
        body=lambda w: {"name": "Uploaded", "project": w.p.pk, "file": upload("c.csv", CYCLE_CSV)},
    ),
    # ---- architectures
    *list_and_read("architecture", "architecture", "spec", "figures"),
    Endpoint(
        "architecture-list",
        "POST",
        CREATE,
        body=spec_document("Arch new"),
        query=lambda w: {"project": w.p.pk},
    ),
    Endpoint(
        "architecture-spec", "PUT", CHANGE, target="architecture", body=spec_document("Arch P")
    ),
    Endpoint("architecture-detail", "DELETE", DELETE, target="architecture"),
    Endpoint(
        "architecture-import-fastsim",
        "POST",
        CREATE,
        body=lambda w: {"project": w.p.pk, "yaml": BOLT.read_text(), "name": "Bolt P"},
    ),
    # ---- runs and studies
    *list_and_read("run", "run", "results", "series", "spec"),
    Endpoint(
        "run-list",
        "POST",
        SUBMIT,
        body=lambda w: {"architecture": w.get("architecture").pk, "test": "ivm60"},
        ref="architecture",
    ),
    Endpoint("run-detail", "DELETE", DELETE, target="run"),
    *list_and_read("study", "study", "results"),
    Endpoint(
        "study-list",
        "POST",
        SUBMIT,
        body=lambda w: {
            "name": "Study new",
            "architectures": [w.get("architecture").pk],
            "tests": ["ivm60"],
        },
        ref="architectures",
    ),
    Endpoint("study-detail", "DELETE", DELETE, target="study"),
    # ---- risk and trade-off
    *list_and_read("riskmatrix", "risk_matrix", "summary"),
    *crud(
        "riskmatrix",
        "risk_matrix",
        lambda w: {"name": "RM new", "project": w.p.pk, "architectures": [pk("architecture")(w)]},
        {"description": "candidates"},
        lambda w: {"name": "RM P2", "project": w.p.pk, "architectures": [pk("architecture")(w)]},
    ),
    *list_and_read("riskcase", "risk_case"),
    *crud(
        "riskcase",
        "risk_case",
        lambda w: {"matrix": pk("risk_matrix")(w), "name": "RC new"},
        {"description": "a failure mode"},
        lambda w: {"matrix": pk("risk_matrix")(w), "name": "RC P2"},
        ref="matrix",
    ),
    *list_and_read("riskrating", "risk_rating"),
    *crud(
        "riskrating",
        "risk_rating",
        lambda w: {
            "risk_case": pk("risk_case")(w),
            "architecture": pk("architecture")(w),
            "severity": 2,
            "occurrence": 3,
            "detection": 4,
        },
        {"severity": 4},
        lambda w: {
            "risk_case": pk("risk_case")(w),
            "architecture": pk("architecture")(w),
            "severity": 5,
            "occurrence": 5,
            "detection": 5,
        },
        ref="risk_case",
    ),
    *list_and_read("tradeoffmatrix", "trade_off_matrix", "summary"),
    *crud(
        "tradeoffmatrix",
        "trade_off_matrix",
        lambda w: {"name": "TM new", "project": w.p.pk, "architectures": [pk("architecture")(w)]},
        {"description": "weighted"},
        lambda w: {"name": "TM P2", "project": w.p.pk, "architectures": [pk("architecture")(w)]},
    ),
    *list_and_read("tradeoffcriterion", "criterion"),
    *crud(
        "tradeoffcriterion",
        "criterion",
        lambda w: {
            "matrix": pk("trade_off_matrix")(w),
            "name": "mass",
            "direction": "lower",
            "weight": 1,
        },
        {"weight": 2.0},
        lambda w: {
            "matrix": pk("trade_off_matrix")(w),
            "name": "cost",
            "direction": "higher",
            "weight": 3,
        },
        ref="matrix",
    ),
    *list_and_read("tradeoffscore", "score"),
    *crud(
        "tradeoffscore",
        "score",
        lambda w: {
            "criterion": pk("criterion")(w),
            "architecture": pk("architecture")(w),
            "value": 2,
        },
        {"value": 3.0},
        lambda w: {
            "criterion": pk("criterion")(w),
            "architecture": pk("architecture")(w),
            "value": 4,
        },
        ref="criterion",
    ),
    # ---- logged drives, validation, calibration, sweeps
    *list_and_read("drivelog", "drive_log", "data"),
    Endpoint(
        "drivelog-list",
        "POST",
        CREATE,
        body=lambda w: {"name": "Log new", "project": w.p.pk, "csv": LOG_CSV},
    ),
    Endpoint(
        "drivelog-upload",
        "POST",
        CREATE,
        multipart=True,
        body=lambda w: {
            "name": "Log up",
            "project": w.p.pk,
            "file": upload("d.csv", LOG_CSV.encode()),
        },
    ),
    Endpoint("drivelog-detail", "DELETE", DELETE, target="drive_log"),
    *list_and_read("validation", "validation", "overlays"),
    Endpoint(
        "validation-list",
        "POST",
        SUBMIT,
        body=lambda w: {"architecture": pk("architecture")(w), "log": pk("drive_log")(w)},
        ref="architecture",
    ),
    Endpoint("validation-detail", "DELETE", DELETE, target="validation"),
    *list_and_read("calibration", "calibration", "results"),
    Endpoint(
        "calibration-list",
        "POST",
        SUBMIT,
        body=lambda w: {
            "architecture": pk("architecture")(w),
            "parameters": ["body.drag_coefficient"],
            "targets": [{"test": "hwfet", "metric": "energy_kwh_per_100mi", "value": 20.0}],
        },
        ref="architecture",
    ),
    Endpoint("calibration-detail", "DELETE", DELETE, target="calibration"),
    *list_and_read("sweep", "sweep", "results"),
    Endpoint(
        "sweep-list",
        "POST",
        SUBMIT,
        body=lambda w: {
            "name": "Sweep new",
            "architecture": pk("architecture")(w),
            "parameters": [{"path": "body.mass_kg", "values": [2000, 2100]}],
            "tests": ["ivm60"],
        },
        ref="architecture",
    ),
    Endpoint(
        "sweep-submit",
        "POST",
        dict(owner=202, editor=202, viewer=403, outsider=404),
        target="sweep",
    ),
    Endpoint("sweep-detail", "DELETE", DELETE, target="sweep"),
    # ---- requirements, test plan, evidence
    *list_and_read("requirement", "requirement", "history", "evidence"),
    *crud(
        "requirement",
        "requirement",
        lambda w: {
            "identifier": "PSC-NEW-1",
            "title": "New",
            "text": "a new requirement",
            "category": "performance",
            "project": w.p.pk,
        },
        {"title": "IVM-60 (changed)"},
        lambda w: {
            "identifier": "PSC-P-1",
            "title": "IVM-60 again",
            "text": "IVM-60 at most 6.4 s",
            "category": "performance",
            "project": w.p.pk,
        },
    ),
    Endpoint(
        "requirement-status-counts",
        "GET",
        LIST,
        setup=("requirement",),
        check=counts_only_p_for_members,
    ),
    Endpoint(
        "requirement-export",
        "GET",
        EXPORT,
        query=lambda w: {"project": w.p.pk},
        setup=("requirement",),
        check=exports_p,
    ),
    Endpoint(
        "requirement-import-file",
        "POST",
        IMPORT,
        multipart=True,
        body=lambda w: {"project": w.p.pk, "file": upload("set.csv", import_csv())},
    ),
    *list_and_read("testleg", "test_leg"),
    *crud(
        "testleg",
        "test_leg",
        lambda w: {"identifier": "TL-NEW", "name": "New", "kind": "performance", "project": w.p.pk},
        {"name": "Performance (changed)"},
        lambda w: {"identifier": "TL-P", "name": "Perf", "kind": "performance", "project": w.p.pk},
    ),
    *list_and_read("testcase", "test_case", "history"),
    *crud(
        "testcase",
        "test_case",
        lambda w: {"identifier": "TC-NEW", "title": "New", "leg": pk("test_leg")(w)},
        {"title": "IVM-60 (changed)"},
        lambda w: {"identifier": "TC-P-1", "title": "IVM-60 again", "leg": pk("test_leg")(w)},
        ref="leg",
    ),
    Endpoint(
        "testcase-run-scenario",
        "POST",
        dict(owner=201, editor=201, viewer=403, outsider=404),
        target="test_case",
    ),
    *list_and_read("testlog", "test_log"),
    Endpoint(
        "testlog-list",
        "POST",
        CREATE,
        body=lambda w: {"name": "Track new", "project": w.p.pk, "values": {"ivm60_s": 6.2}},
    ),
    Endpoint(
        "testlog-upload",
        "POST",
        CREATE,
        multipart=True,
        body=lambda w: {
            "name": "Track up",
            "project": w.p.pk,
            "file": upload("l.csv", TEST_LOG_CSV),
        },
    ),
    Endpoint("testlog-detail", "DELETE", DELETE, target="test_log"),
    *list_and_read("verification", "verification"),
    Endpoint(
        "verification-list",
        "POST",
        CREATE,
        body=lambda w: {"test_case": pk("test_case")(w), "test_log": pk("test_log")(w)},
        ref="test_case",
    ),
    Endpoint("verification-detail", "DELETE", DELETE, target="verification"),
    # ---- the compliance matrix: an unseen architecture is a reference that does not exist
    Endpoint(
        "compliance-list",
        "GET",
        dict(owner=200, editor=200, viewer=200, outsider=400),
        query=lambda w: {"architectures": pk("architecture")(w)},
        ref="architectures",
    ),
]


def router_endpoints() -> set[tuple[str, str]]:
    """(URL name, method) of every route of the API's router (format suffixes aside)."""
    found = set()
    for pattern in router.urls:
        if pattern.name is None or "format" in pattern.pattern.regex.groupindex:
            continue
        actions = getattr(pattern.callback, "actions", None) or {"get": "root"}
        # HEAD is answered by the GET handler
        found.update((pattern.name, method.upper()) for method in actions if method != "head")
    return found


def test_every_route_is_in_the_table():
    table = [(e.name, e.method) for e in ENDPOINTS]
    assert len(table) == len(set(table)), "a (route, method) is in the table twice"
    routes = router_endpoints()
    assert sorted(routes - set(table)) == [], "routes without a row in ENDPOINTS"
    assert sorted(set(table) - routes) == [], "rows of ENDPOINTS the router does not have"


def send(client, endpoint: Endpoint, url: str, data: dict | None):
    method = getattr(client, endpoint.method.lower())
    if data is None:
        return method(url)
    return method(url, data, format="multipart" if endpoint.multipart else "json")


def listed_keys(body: Any) -> set[str]:
    rows = body["results"] if isinstance(body, dict) else body
    return {str(row["id"]) for row in rows}


@pytest.mark.parametrize("role", ROLES)
@pytest.mark.parametrize("endpoint", ENDPOINTS, ids=str)
def test_each_role_gets_what_the_rules_say(world, no_dispatch, endpoint, role):
    target = world.get(endpoint.target) if endpoint.target else None
    listed = world.get(endpoint.listed) if endpoint.listed else None
    for name in endpoint.setup:
        world.get(name)
    url = endpoint.url(world)
    data = endpoint.body(world) if endpoint.body else None
    client = world.client(role)
    expected = endpoint.expect[role]
    if expected >= 400:
        counts, row = row_counts(), row_of(target)

    response = send(client, endpoint, url, data)

    assert response.status_code == expected, (
        f"{endpoint} as {role}: expected {expected}, got {response.status_code}: "
        f"{response.content[:300]!r}"
    )
    if expected >= 400:
        assert row_counts() == counts, "a refused request wrote rows"
        assert row_of(target) == row, "a refused request changed the object"
    if expected == 204:
        assert row_of(target) is None, "the object is still there"
    if expected in (201, 202) and "project" in response.json():
        assert response.json()["project"] == world.p.pk, "the new object is not in P"
    if expected == 403:
        detail = str(response.json().get("detail", ""))
        project = describe(world.p.pk)
        assert endpoint.needs in detail and project in detail, (
            f"the 403 body should name the {endpoint.needs} role and {project}: {detail!r}"
        )
    if expected == 400 and role == "outsider":
        body = response.json()
        assert endpoint.ref in body, body
        if endpoint.ref != "project":
            assert "does not exist" in str(body[endpoint.ref]), body
    if listed is not None:
        shown = key_of(listed) in listed_keys(response.json())
        assert shown == (role != "outsider"), (
            f"{role}'s list {'shows' if shown else 'hides'} P's object"
        )
    if endpoint.check is not None:
        endpoint.check(world, role, response)


SUBMISSIONS = [e for e in ENDPOINTS if e.expect is SUBMIT]


@pytest.mark.parametrize("role", ["viewer", "outsider"])
@pytest.mark.parametrize("endpoint", SUBMISSIONS, ids=str)
def test_a_refused_submission_with_an_idempotency_key_writes_nothing(
    world, no_dispatch, endpoint, role
):
    data = endpoint.body(world)
    client = world.client(role)
    counts = row_counts()
    response = client.post(endpoint.url(world), data, format="json", HTTP_IDEMPOTENCY_KEY="k-1")
    assert response.status_code == endpoint.expect[role], response.content
    assert row_counts() == counts
