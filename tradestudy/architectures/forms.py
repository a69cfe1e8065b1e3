"""The architecture forms: the comparison's choices, the builder, running the missing figures,
and the edit page's spec form and spec upload."""

from __future__ import annotations

import copy
import json
import math
import re
from typing import Any

from django import forms
from django.core.exceptions import ValidationError
from django.db.models import Q
from django.forms.models import construct_instance
from django.http import QueryDict

import simcore
from evstudy.projects import access
from evstudy.projects.forms import ProjectChoiceMixin, offer, scope, with_project
from evstudy.projects.models import unique_in_project
from evstudy.uploads import form_text
from simcore.errors import SpecError
from simcore.fastsim_import import parse_fastsim_yaml
from simcore.procedures import refusal
from simcore.spec import SCHEMA, Field, parse_spec
from tradestudy.choices import STRATEGY_FORM_CHOICES, TEST_CHOICES, strategy_label
from tradestudy.comparison import TRACE_CYCLES
from tradestudy.formatting import input_number, spec_label
from tradestudy.forms import STRATEGY_HELP, StrategySelect
from tradestudy.models import Architecture
from tradestudy.spec_fields import _bound_text, split_error_path

REGEN_CHOICES = [("on", "regen on"), ("off", "regen off")]


def chosen_ids(query: QueryDict) -> list[str]:
    """The ``architectures`` values of a query, repeated (``=1&architectures=2``) or in one
    comma-separated value (``=1,2``), blanks dropped."""
    return [
        piece.strip()
        for raw in query.getlist("architectures")
        for piece in raw.split(",")
        if piece.strip()
    ]


def with_chosen_ids(query: QueryDict) -> QueryDict:
    """A copy of ``query`` whose ``architectures`` are one id per value."""
    data = query.copy()
    data.setlist("architectures", chosen_ids(query))
    return data


class CompareForm(forms.Form):
    architectures = forms.ModelMultipleChoiceField(
        queryset=Architecture.objects.order_by("name"),
        widget=forms.CheckboxSelectMultiple,
        help_text="choose 2 to 5",
    )
    cycle = forms.ChoiceField(
        choices=[(c, c.upper()) for c in TRACE_CYCLES],
        initial="udds",
        required=False,
        help_text="drive cycle of the speed, torque and SoC traces",
    )
    baseline = forms.IntegerField(
        required=False,
        widget=forms.HiddenInput,
        help_text="the architecture the deltas are taken against (default: the first)",
    )

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        field = self.fields["architectures"]
        field.queryset = field.queryset.select_related("project")
        scope(field, user, act=False, label=with_project(str, user))

    def clean_architectures(self):
        chosen = self.cleaned_data["architectures"]
        if not 2 <= len(chosen) <= 5:
            raise ValidationError(f"choose 2 to 5 architectures (got {len(chosen)})")
        return chosen

    def clean_cycle(self):
        return self.cleaned_data.get("cycle") or "udds"


LIBRARY_FIELDS = ("body", "battery", "front_drive_unit", "rear_drive_unit")


class ArchitectureForm(ProjectChoiceMixin, forms.ModelForm):
    """A new architecture from library rows (the shared library's and its project's); the
    model's validation (simcore's parse_spec included) reports on the field at fault."""

    strategy = forms.ChoiceField(
        choices=STRATEGY_FORM_CHOICES,
        initial=SCHEMA["controller"].children["strategy"].default,
        widget=StrategySelect,
        help_text=STRATEGY_HELP,
    )
    regen = forms.BooleanField(required=False, initial=True, label="Regenerative braking")
    tests = forms.MultipleChoiceField(
        choices=TEST_CHOICES,
        required=False,
        widget=forms.CheckboxSelectMultiple,
        label="Run these tests now",
        help_text="submits a study for the new architecture",
    )

    class Meta:
        model = Architecture
        fields = ["name", "body", "battery", "front_drive_unit", "rear_drive_unit"]

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.fields["battery"].required = True
        self.fields["front_drive_unit"].help_text = "optional; at least one drive unit"
        self.fields["rear_drive_unit"].help_text = "optional; at least one drive unit"
        for name in LIBRARY_FIELDS:
            field = self.fields[name]
            field.queryset = field.queryset.select_related("project")
            scope(field, user, act=False, label=with_project(str, user))
        self.setup_project(user)

    def clean(self):
        cleaned = super().clean()
        project = self.clean_project_choice()
        if project is not None:
            self.instance.project = project
            self.same_project_errors(project, {f: cleaned.get(f) for f in LIBRARY_FIELDS})
        if not cleaned.get("front_drive_unit") and not cleaned.get("rear_drive_unit"):
            message = "choose a front or a rear drive unit (or both)"
            self.add_error("front_drive_unit", message)
            self.add_error("rear_drive_unit", message)
        strategy = cleaned.get("strategy") or "FR"
        problem = next(
            filter(None, (refusal(strategy, t) for t in cleaned.get("tests") or [])), None
        )
        if problem:
            self.add_error("tests", problem)
        # The controller is not a form field; the model's clean validates the whole document.
        self.instance.controller = {
            "strategy": cleaned.get("strategy") or "FR",
            "regen": bool(cleaned.get("regen")),
        }
        return cleaned

    def _post_clean(self):
        if not self.has_error("front_drive_unit"):
            super()._post_clean()
            return
        # clean() has reported the missing drive unit; the model's clean would say it again
        validate_name_only(self)


class RunMissingForm(forms.Form):
    """The architectures of a comparison (the view answers 404 for one the user cannot see)."""

    architectures = forms.ModelMultipleChoiceField(queryset=Architecture.objects.all())


class FastsimImportForm(ProjectChoiceMixin, forms.Form):
    file = forms.FileField(label="FASTSim 3 vehicle (YAML)")
    name = forms.CharField(required=False, max_length=200, help_text="blank: the file's name")

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.setup_project(user)
        # the new-architecture page holds this form and ArchitectureForm: ids of their own
        self.auto_id = "id_fastsim_%s"

    def clean(self):
        cleaned = super().clean()
        self.clean_project_choice()
        return cleaned

    def clean_file(self):
        upload = self.cleaned_data["file"]
        text = form_text(upload)
        try:
            self.document = parse_fastsim_yaml(text, source=upload.name or "")
        except simcore.SimcoreInputError as exc:
            raise ValidationError(str(exc)) from None
        return upload


# ---------------------------------------------------------------------------------------------
# Editing an architecture: its spec in a form, and the spec document uploaded whole

# The objects of the spec edited key by key, and their headings on the page.
SPEC_SECTIONS = {"controller": "Controller calibration", "environment": "Environment"}
# A key's label (its words and unit) is tradestudy.formatting's spec_label, shared with the
# pages that show the spec.
_INTEGER = re.compile(r"[+-]?\d+")


def _default_text(f: Field) -> str:
    if f.kind == "bool":
        return "on" if f.default else "off"
    if f.kind in ("number", "integer"):
        return input_number(f.default)
    return str(f.default)


def _defaults_document(children: dict) -> str:
    """The defaults of an object's keys, as the JSON a user would type."""
    defaults = {
        key: int(c.default)
        if isinstance(c.default, float) and c.default.is_integer()
        else c.default
        for key, c in children.items()
        if c.default is not None
    }
    return json.dumps(defaults)


def spec_field_help(f: Field) -> str:
    """What the form says under a spec key's field: its doc, bounds and what blank means."""
    parts = [f.doc] if f.doc else []
    if f.kind == "object":
        keys = []
        for key, child in f.children.items():
            details = [_bound_text(child)]
            if child.default is not None:
                details.append(f"default {_default_text(child)}")
            details = [d for d in details if d]
            keys.append(f"{key} ({', '.join(details)})" if details else key)
        parts.append(f"a JSON object of {', '.join(keys)}")
        parts.append("blank: simcore's defaults")
    elif not f.choices and f.kind != "bool":
        bounds = _bound_text(f)
        if bounds:
            parts.append(f"must be {bounds}")
        if f.default is not None:
            parts.append(f"blank: simcore's default ({_default_text(f)})")
        else:
            parts.append("blank: left to simcore")
    return "; ".join(parts)


def json_or_error(text: str) -> Any:
    """The JSON value of ``text``; a syntax error as a ValidationError naming its line."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValidationError(
            f"bad JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None


class SpecNumberField(forms.Field):
    """A number of the spec, typed as text: blank is None; a whole number stays an int (so a
    document keeps ``298`` as it was given); anything else is a finite float. The bounds are
    checked by parse_spec with the rest of the document."""

    widget = forms.TextInput

    def __init__(self, *, integer: bool = False, **kwargs: Any):
        self.integer = integer
        super().__init__(**kwargs)

    def to_python(self, value: Any) -> int | float | None:
        if value is None or isinstance(value, (int, float)) and not isinstance(value, bool):
            return value
        text = str(value).strip()
        if not text:
            return None
        if _INTEGER.fullmatch(text):
            return int(text)
        if self.integer:
            raise ValidationError(f"must be a whole number (got {text!r})")
        try:
            number = float(text)
        except ValueError:
            raise ValidationError(f"must be a number (got {text!r})") from None
        if not math.isfinite(number):
            raise ValidationError(f"must be finite (got {text!r})")
        return number


class SpecJSONField(forms.Field):
    """A nested object or list of the spec, as JSON text; a syntax error names its line."""

    widget = forms.Textarea

    def to_python(self, value: Any) -> Any:
        if value is None or not isinstance(value, str):
            return value
        if not value.strip():
            return None
        return json_or_error(value)

    def prepare_value(self, value: Any) -> str:
        if value is None:
            return ""
        # the text as typed when the form comes back with errors, else the stored value
        return value if isinstance(value, str) else json.dumps(value)


def spec_form_field(key: str, f: Field) -> forms.Field:
    """The form field of one spec key (never required: blank leaves the key out)."""
    common = {"required": False, "label": spec_label(key), "help_text": spec_field_help(f)}
    if f.kind in ("number", "integer"):
        attrs = {"inputmode": "numeric" if f.kind == "integer" else "decimal"}
        if f.default is not None:
            attrs["placeholder"] = input_number(f.default)
        return SpecNumberField(
            integer=f.kind == "integer", widget=forms.TextInput(attrs=attrs), **common
        )
    if f.kind == "bool":
        choices = [("", f"default: {_default_text(f)}"), ("on", "on"), ("off", "off")]
        return forms.TypedChoiceField(
            choices=choices, coerce=lambda value: value == "on", empty_value=None, **common
        )
    if f.choices:
        name = strategy_label if f.kind == "strategy" else str
        blank = f"default: {name(f.default)}" if f.default is not None else "left to simcore"
        choices = [("", blank), *((choice, name(choice)) for choice in f.choices)]
        widget = StrategySelect if f.kind == "strategy" else forms.Select
        return forms.TypedChoiceField(choices=choices, empty_value=None, widget=widget, **common)
    if f.kind == "string":
        attrs = {"placeholder": f.default} if f.default else {}
        return forms.CharField(empty_value=None, widget=forms.TextInput(attrs=attrs), **common)
    attrs = {"rows": 2, "spellcheck": "false"}
    if f.kind == "object":
        attrs["placeholder"] = _defaults_document(f.children)
    return SpecJSONField(widget=forms.Textarea(attrs=attrs), **common)


def _initial_value(value: Any, f: Field) -> Any:
    """A stored spec value as its form field shows it."""
    if f.kind == "bool" and isinstance(value, bool):
        return "on" if value else "off"
    if f.kind == "strategy" and isinstance(value, str):
        return value.upper()
    return value


def same_spec_value(stored: Any, given: Any, f: Field) -> bool:
    """Whether a value from the form is the one stored (``298`` and ``298.0`` are; ``po`` and
    ``PO`` are the same strategy), so that an unchanged field keeps the stored value verbatim."""
    if stored is None:
        return False
    if f.kind == "strategy":
        return isinstance(stored, str) and stored.upper() == given.upper()
    if isinstance(stored, bool) or isinstance(given, bool):
        return stored is given
    return stored == given


def validate_name_only(form: forms.ModelForm) -> None:
    """Put a model form's values on its instance and check only that the name is unique in the
    project: the form has already reported what else is wrong, and the model's own clean
    would report it again (or on a field the form does not have)."""
    construct_instance(form, form.instance, form._meta.fields, form._meta.exclude)
    try:
        unique_in_project(form.instance, "name")
    except ValidationError as exc:
        form._update_errors(exc)


class ArchitectureEditForm(forms.ModelForm):
    """An architecture's name and library parts, and every key of its spec's controller and
    environment: one field each, generated from simcore.spec.SCHEMA with its unit, bounds and
    default. A blank field leaves its key out of the document (simcore's default applies);
    the whole document is checked with parse_spec and an error reported at the field it
    names. Library parts: as ArchitectureForm, offered from the architecture's project and
    the shared library."""

    class Meta:
        model = Architecture
        fields = ["name", *LIBRARY_FIELDS, "drive_unit_order"]
        labels = {"drive_unit_order": "Drive-unit order in the document"}

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        project_id = self.instance.project_id
        for name in LIBRARY_FIELDS:
            field = self.fields[name]
            field.queryset = field.queryset.select_related("project")
            scope(field, user, act=False, label=with_project(str, user))
            # every visible row is accepted (one of another project is refused by name)
            offer(field, field.queryset.filter(Q(project_id=project_id) | Q(project__isnull=True)))
        self.fields["front_drive_unit"].help_text = "optional; at least one drive unit"
        self.fields["rear_drive_unit"].help_text = "optional; at least one drive unit"
        self.fields["drive_unit_order"].help_text = "which unit the spec lists first (AWD)"
        self.spec_keys: dict[str, tuple[str, str]] = {}
        for section in SPEC_SECTIONS:
            stored = getattr(self.instance, section)
            stored = stored if isinstance(stored, dict) else {}
            for key, f in SCHEMA[section].children.items():
                name = f"{section}__{key}"
                self.fields[name] = spec_form_field(key, f)
                self.spec_keys[name] = (section, key)
                if stored.get(key) is not None:
                    self.initial.setdefault(name, _initial_value(stored[key], f))

    @property
    def fieldsets(self) -> list[dict[str, Any]]:
        """The page's groups of fields: the name and library parts, then each spec object."""
        groups = [
            {
                "id": "parts",
                "legend": "Name and library parts",
                "fields": [self[name] for name in self._meta.fields],
            }
        ]
        for section, legend in SPEC_SECTIONS.items():
            names = [name for name, (s, _) in self.spec_keys.items() if s == section]
            groups.append(
                {"id": section, "legend": legend, "fields": [self[name] for name in names]}
            )
        return groups

    def clean(self):
        cleaned = super().clean()
        units = ("front_drive_unit", "rear_drive_unit")
        if not any(cleaned.get(u) for u in units) and not any(self.has_error(u) for u in units):
            for unit in units:
                self.add_error(unit, "choose a front or a rear drive unit (or both)")
        related = {name: cleaned.get(name) for name in LIBRARY_FIELDS}
        for name, errors in access.check_same_project(self.instance.project_id, related).items():
            self.add_error(name, errors)
        blocks = {section: self._spec_block(section, cleaned) for section in SPEC_SECTIONS}
        if not self.errors:
            self._check_document(cleaned, blocks)
        return cleaned

    def _spec_block(self, section: str, cleaned: dict) -> dict | None:
        """The section's object as the form gives it: the stored object (its notes kept) with
        each key set, a blank one left out, an unchanged one kept as stored."""
        stored = getattr(self.instance, section)
        block = copy.deepcopy(stored) if isinstance(stored, dict) else {}
        children = SCHEMA[section].children
        for name, (of, key) in self.spec_keys.items():
            if of != section or name not in cleaned:
                continue
            value = cleaned[name]
            if value is None:
                if block.get(key) is not None:
                    del block[key]
            elif not same_spec_value(block.get(key), value, children[key]):
                block[key] = value
        return None if stored is None and not block else block

    def _check_document(self, cleaned: dict, blocks: dict) -> None:
        """parse_spec on the document the form gives; its error at the field it names."""
        candidate = Architecture(
            project_id=self.instance.project_id,
            name=cleaned["name"],
            body=cleaned["body"],
            battery=cleaned.get("battery"),
            front_drive_unit=cleaned.get("front_drive_unit"),
            rear_drive_unit=cleaned.get("rear_drive_unit"),
            drive_unit_order=cleaned["drive_unit_order"],
            controller=blocks["controller"],
            environment=blocks["environment"],
            notes=self.instance.notes,
            extra=self.instance.extra,
        )
        try:
            parse_spec(candidate.to_spec())
        except SpecError as exc:
            self.add_error(*self._error_place(exc, candidate))
            return
        self.instance.controller = blocks["controller"]
        self.instance.environment = blocks["environment"]

    def _error_place(self, exc: SpecError, candidate: Architecture) -> tuple[str | None, str]:
        """The form field a SpecError belongs to (None: the whole form), and its message."""
        top, rest = split_error_path(exc.field, "")
        if top in SPEC_SECTIONS:
            key, below = split_error_path(rest, "")
            name = f"{top}__{key}"
            if name in self.fields:
                return name, f"{below}: {exc.message}" if below else exc.message
            return None, str(exc)
        name = candidate._field_for_error(exc.field)
        return (name if name in self.fields else None), str(exc)

    def _post_clean(self):
        if self.errors:
            validate_name_only(self)
            return
        super()._post_clean()


class SpecUploadForm(forms.Form):
    """A vehicle-spec/1 JSON document that replaces an architecture's spec whole."""

    file = forms.FileField(
        label="Vehicle spec document (vehicle-spec/1 JSON)",
        help_text="replaces the name, the library parts, the controller and the environment",
    )

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # the edit page holds this form and ArchitectureEditForm: ids of its own
        self.auto_id = "id_spec_%s"

    def clean_file(self):
        upload = self.cleaned_data["file"]
        document = json_or_error(form_text(upload))
        if not isinstance(document, dict):
            raise ValidationError("a vehicle spec must be a JSON object")
        self.document = document
        return upload
