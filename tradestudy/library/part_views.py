"""The library pages of drive units, vehicle bodies and batteries: the parts a user sees (the
shared library and the user's projects), each part's values with their units and the
architectures that use it, and its edit and new forms (checked by the model, so by simcore's
schema, each error at its field). A drive unit's page draws its torque-speed envelope and its
efficiency map, and with ``?run=<uuid>`` the run's operating points on that map.

A part of another project is a 404; changing a part needs the editor role in its project, and
only administrators change the shared library (403 on a POST, a note on the page).
"""

from __future__ import annotations

import uuid
from collections import Counter
from dataclasses import dataclass
from functools import reduce
from operator import or_
from urllib.parse import urlencode

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.db import transaction
from django.db.models import Q, QuerySet
from django.http import Http404
from django.shortcuts import get_object_or_404, redirect, render
from django.urls import NoReverseMatch, reverse

from evstudy.projects import access
from evstudy.web.roles import editor_somewhere, may_create, may_edit
from simcore.spec import SCHEMA
from simcore.units import RADPS_TO_RPM
from tradestudy.figures import physics_of
from tradestudy.formatting import exact, spec_key_parts, spec_label
from tradestudy.library import charts
from tradestudy.library.forms import extra_spec_keys, json_text, part_form
from tradestudy.models import Architecture, Battery, DriveUnit, Run, RunSeries, VehicleBody
from tradestudy.spec_fields import SECTIONS, SpecFragmentModel, spec_help


@dataclass(frozen=True)
class PartKind:
    """One kind of library part: its model, how the pages name it, the columns of its list and
    the architecture fields that point at it."""

    slug: str
    model: type[SpecFragmentModel]
    singular: str
    plural: str
    columns: tuple[str, ...]
    used_as: tuple[str, ...]

    def url_name(self, page: str) -> str:
        """The URL name of one of its pages: list, new, detail or edit."""
        return f"tradestudy:{self.slug}-{page}"

    @property
    def list_url(self) -> str:
        return reverse(self.url_name("list"))

    @property
    def new_url(self) -> str:
        return reverse(self.url_name("new"))

    @property
    def detail_name(self) -> str:
        return self.url_name("detail")

    @property
    def edit_name(self) -> str:
        return self.url_name("edit")

    @property
    def headers(self) -> list[dict]:
        """The list's columns: label (with the unit) and whether it holds numbers."""
        numeric = {f.name for f in self.model._meta.fields if f.get_internal_type() == "FloatField"}
        return [{"label": spec_label(key), "num": key in numeric} for key in self.columns]


KINDS = {
    kind.slug: kind
    for kind in (
        PartKind(
            "drive-unit",
            DriveUnit,
            "drive unit",
            "drive units",
            ("maker", "peak_power_kw", "peak_torque_nm", "max_speed_rpm", "gear_ratio"),
            ("front_drive_unit", "rear_drive_unit"),
        ),
        PartKind(
            "body",
            VehicleBody,
            "vehicle body",
            "vehicle bodies",
            ("mass_kg", "drag_coefficient", "frontal_area_m2", "tyre_rolling_radius_m"),
            ("body",),
        ),
        PartKind(
            "battery",
            Battery,
            "battery",
            "batteries",
            ("capacity_kwh", "nominal_voltage_v", "max_discharge_power_kw", "max_charge_power_kw"),
            ("battery",),
        ),
    )
}


def _kind(slug: str) -> PartKind:
    return KINDS[slug]


def _visible(request, kind: PartKind) -> QuerySet:
    return access.visible(kind.model.objects.select_related("project"), request.user)


def _may_change(user, part) -> bool:
    """Editors of the part's project; the shared library's parts: administrators only."""
    return user.is_superuser or may_edit(user, part)


def _read_only_note(part) -> str:
    if part.project_id is None:
        return "The shared library is read-only: only administrators change its parts."
    return ""


def _users_of(kind: PartKind, part) -> QuerySet:
    """Every architecture that uses the part, whatever its project."""
    return Architecture.objects.filter(reduce(or_, (Q(**{f: part}) for f in kind.used_as)))


def usage_counts(kind: PartKind) -> Counter:
    """Part id -> how many architectures use it (an architecture with the same unit on both
    axles counts once)."""
    counts: Counter = Counter()
    for row in Architecture.objects.values_list(*(f"{f}_id" for f in kind.used_as)):
        for part_id in set(row) - {None}:
            counts[part_id] += 1
    return counts


def architecture_url(pk: int) -> str | None:
    try:
        return reverse("tradestudy:architecture-detail", args=[pk])
    except NoReverseMatch:
        return None


def part_notes(part: SpecFragmentModel) -> list[tuple[str, str]]:
    """The part's notes as (what it is about, note): a note per key, or one for the part."""
    notes = part.notes
    if isinstance(notes, dict):
        return [(spec_label(key), _format(value)) for key, value in notes.items()]
    return [("", str(notes))] if notes else []


def _format(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return json_text(value) if isinstance(value, (dict, list)) else str(value)
    return exact(value)


def part_rows(part: SpecFragmentModel) -> list[dict]:
    """The part's values as rows: label, value as text, unit, whether it is a JSON object or a
    number, and what the schema says of the key (its meaning, bounds and default)."""
    section = part.spec_section
    children = SCHEMA[SECTIONS[section]].children
    extra = dict(part.extra or {})
    rows = []
    names = [f.name for f in part._meta.fields if f.editable and f.name not in ("id", "project")]
    keys = [name for name in names if name not in ("notes", "extra")]
    keys += extra_spec_keys(type(part))
    for key in keys:
        value = extra.pop(key, None) if key not in names else getattr(part, key)
        label, unit = spec_key_parts(key)
        rows.append(
            {
                "key": key,
                "label": label,
                "value": _format(value),
                "unit": unit,
                "object": isinstance(value, (dict, list)),
                "number": isinstance(value, (int, float)) and not isinstance(value, bool),
                "schema": spec_help(section, key) if key in children else "library label",
            }
        )
    for key, value in extra.items():
        if key in keys:
            continue  # a key given as null: its own row says "not set"
        rows.append(
            {
                "key": key,
                "label": key,
                "value": _format(value),
                "unit": spec_key_parts(key)[1],
                "object": isinstance(value, (dict, list)),
                "number": isinstance(value, (int, float)) and not isinstance(value, bool),
                "schema": "kept verbatim",
            }
        )
    return rows


# ---------------------------------------------------------------------------------------------
# List, detail


@login_required
def part_list(request, kind: str):
    kind = _kind(kind)
    counts = usage_counts(kind)
    headers = kind.headers
    parts = [
        {
            "part": part,
            "values": [
                {"text": _format(getattr(part, key)), "num": header["num"]}
                for key, header in zip(kind.columns, headers)
            ],
            "used_by": counts.get(part.pk, 0),
        }
        for part in _visible(request, kind)
    ]
    context = {"kind": kind, "kinds": KINDS.values(), "headers": headers, "parts": parts}
    return render(request, "tradestudy/library_list.html", context)


def _architectures(request, kind: PartKind, part) -> tuple[list[dict], int]:
    """The architectures the user sees that use the part (with the axles for a drive unit),
    and how many others use it."""
    users = _users_of(kind, part).select_related("project").order_by("name")
    total = users.count()
    shown = []
    for arch in access.visible(users, request.user):
        axles = [f.removesuffix("_drive_unit") for f in kind.used_as if f.endswith("_drive_unit")]
        where = [axle for axle in axles if getattr(arch, f"{axle}_drive_unit_id") == part.pk]
        shown.append({"arch": arch, "url": architecture_url(arch.pk), "axles": where})
    return shown, total - len(shown)


@login_required
def part_detail(request, pk: int, kind: str):
    kind = _kind(kind)
    part = get_object_or_404(_visible(request, kind), pk=pk)
    architectures, hidden = _architectures(request, kind, part)
    if not request.user.is_superuser:
        hidden = 0  # other projects' architectures are theirs to know about
    context = {
        "kind": kind,
        "kinds": KINDS.values(),
        "part": part,
        "rows": part_rows(part),
        "notes": part_notes(part),
        "architectures": architectures,
        "hidden_architectures": hidden,
        "may_change": _may_change(request.user, part),
        "read_only_note": _read_only_note(part),
        "charts": [],
    }
    if kind.model is DriveUnit:
        context.update(_drive_unit_charts(request, part))
    return render(request, "tradestudy/library_detail.html", context)


# ---------------------------------------------------------------------------------------------
# A drive unit's charts and a run's operating points


def _run_axle(run: Run, part: DriveUnit) -> tuple[str | None, bool]:
    """The axle of the run on which this unit is, and whether the run simulated the unit as it
    is now (its spec holds the same fragment) or an earlier version of it (the run's
    architecture has the unit on that axle, but the spec differs)."""
    own = {k: v for k, v in part.to_spec_fragment().items() if k != "notes"}
    for item in (run.spec or {}).get("drive_units", []):
        fragment = {k: v for k, v in item.items() if k not in ("axle", "notes")}
        if fragment == own:
            return item.get("axle"), True
    for axle in ("front", "rear"):
        if getattr(run.architecture, f"{axle}_drive_unit_id") == part.pk:
            return axle, False
    return None, False


def _overlay(request, part: DriveUnit) -> dict:
    """The run asked for with ``?run=``: its operating points on this unit's map, or why
    there are none. A run the user cannot see is a 404."""
    try:
        run_id = uuid.UUID(request.GET["run"])
    except ValueError:
        raise Http404("no such run") from None
    runs = Run.objects.select_related("architecture__project")
    run = get_object_or_404(access.visible(runs, request.user), pk=run_id)
    out: dict = {"run": run}
    axle, current = _run_axle(run, part)
    if axle is None:
        out["run_note"] = "This run does not use this drive unit."
        return out
    out["run_axle"] = axle
    if not current:
        out["run_note"] = (
            "The run simulated an earlier version of this unit; its points are drawn on the "
            "unit's map as it is now."
        )
    stored = dict(RunSeries.objects.filter(run=run).values_list("part", "pk"))
    if not stored:
        out["run_note"] = "The run has no stored series (yet): no operating points to draw."
        return out
    chosen = request.GET.get("part")
    series = RunSeries.objects.get(pk=stored.get(chosen) or stored[min(stored)])
    out["run_part"], out["run_parts"] = series.part, sorted(stored)
    arrays = series.arrays()
    names = (f"motor_speed_{axle}_radps", f"motor_torque_{axle}_nm")
    if not all(name in arrays for name in names):
        out["run_note"] = "The run's series hold no motor speed and torque of this axle."
        return out
    points, count = charts.operating_points(arrays[names[0]], arrays[names[1]])
    out["points"] = {
        **points,
        "name": f"{run.test_label if series.part == run.test else series.part}: {axle} unit",
    }
    out["point_count"], out["points_shown"] = count, len(points["x"])
    return out


def operating_point_links(run: Run, part: str | None = None) -> list[dict]:
    """For the run's page: per drive unit of its architecture (each a library row), the axle
    and the URL of the unit's page with the run's operating points (of ``part``)."""
    links = []
    for axle, unit in run.architecture.drive_units_by_axle():
        query = {"run": str(run.pk), **({"part": part} if part else {})}
        url = reverse("tradestudy:drive-unit-detail", args=[unit.pk])
        links.append({"axle": axle, "unit": unit, "url": f"{url}?{urlencode(query)}"})
    return links


def _drive_unit_charts(request, part: DriveUnit) -> dict:
    unit = charts.unit_model(part)
    summary = {
        "peak_torque_nm": unit.peak_torque_nm,
        "regen_peak_torque_nm": unit.regen_peak_torque_nm,
        "max_speed_rpm": unit.max_speed_radps * RADPS_TO_RPM,
        "base_speed_rpm": unit.peak_power_w / unit.peak_torque_nm * RADPS_TO_RPM,
        "gear_ratio": unit.gear_ratio,
        "generic": unit.generic,
        "idle": unit.idle,
        "tabulated": unit.envelope_table is not None,
    }
    context: dict = {"unit": summary}
    if request.GET.get("run"):
        context.update(_overlay(request, part))
    context["charts"] = [
        charts.envelope_chart(part, unit),
        charts.efficiency_chart(part, unit, context.get("points")),
    ]
    return context


# ---------------------------------------------------------------------------------------------
# Edit, new


@login_required
def part_edit(request, pk: int, kind: str):
    kind = _kind(kind)
    part = get_object_or_404(_visible(request, kind), pk=pk)
    may_change = _may_change(request.user, part)
    if request.method == "POST":
        access.require_object(request.user, part, access.WRITE, "changing it")
    form = None
    if may_change:
        # the form validates a copy, so the page keeps the part's saved name and values
        edited = kind.model.objects.get(pk=part.pk)
        form = part_form(kind.model)(request.POST or None, instance=edited, user=request.user)
    users = _users_of(kind, part)
    used_by = users.count()
    if request.method == "POST" and form is not None and form.is_valid():
        with transaction.atomic():
            saved = form.save()
        changed = physics_of(part.to_spec_fragment()) != physics_of(saved.to_spec_fragment())
        stale = (
            f"; {used_by} architecture{'s' if used_by != 1 else ''} use it: their figures are "
            "stale until they are run again"
            if used_by and changed
            else ""
        )
        messages.success(request, f"{kind.singular} {saved} saved{stale}")
        return redirect(kind.url_name("detail"), saved.pk)
    context = {
        "kind": kind,
        "kinds": KINDS.values(),
        "part": part,
        "form": form,
        "used_by": used_by,
        "used_by_shown": access.visible(users, request.user).count(),
        "read_only_note": _read_only_note(part),
    }
    status = 400 if request.method == "POST" else 200
    return render(request, "tradestudy/library_form.html", context, status=status)


@login_required
@editor_somewhere
def part_new(request, kind: str):
    kind = _kind(kind)
    form_class = part_form(kind.model)
    form = form_class(request.POST or None, user=request.user) if may_create(request.user) else None
    if request.method == "POST" and form.is_valid():
        with transaction.atomic():
            part = form.save()
        messages.success(request, f"{kind.singular} {part} created")
        return redirect(kind.url_name("detail"), part.pk)
    context = {"kind": kind, "kinds": KINDS.values(), "part": None, "form": form}
    status = 400 if request.method == "POST" else 200
    return render(request, "tradestudy/library_form.html", context, status=status)
