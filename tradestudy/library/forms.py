"""Forms of the library pages: a drive-cycle CSV upload (a bad file's line named on the file
field), a run of an architecture on a cycle, and the edit form of a drive unit, a body or a
battery."""

from __future__ import annotations

import json
from functools import cache
from typing import Any

from django import forms
from django.core.exceptions import NON_FIELD_ERRORS, ValidationError
from django.db import models

from evstudy.projects import access
from evstudy.projects.forms import ProjectChoiceMixin
from evstudy.uploads import form_text
from simcore.cycles import parse_cycle_csv
from simcore.errors import CycleError, SpecError
from simcore.spec import SCHEMA, parse_spec
from tradestudy.formatting import input_number, spec_label
from tradestudy.forms import (
    REGEN_OR_SPEC,
    ArchitectureJobForm,
    regen_value,
    strategy_field,
)
from tradestudy.library.cycles import cycle_values
from tradestudy.models import Architecture, DriveCycle
from tradestudy.spec_fields import (
    SECTIONS,
    SpecFragmentModel,
    document_for_fragment,
    spec_help,
    split_error_path,
)


class CycleUploadForm(ProjectChoiceMixin, forms.Form):
    project_help = "the project the cycle belongs to"

    name = forms.CharField(max_length=100)
    description = forms.CharField(required=False, widget=forms.Textarea(attrs={"rows": 2}))
    file = forms.FileField(
        label="Speed trace (CSV)",
        help_text="time_s and one of speed_mps, speed_kph, speed_mph; optional grade",
    )

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.setup_project(user)

    def clean_name(self):
        name = self.cleaned_data["name"]
        if DriveCycle.objects.filter(name=name).exists():
            raise ValidationError("a cycle with this name already exists")
        return name

    def clean_file(self):
        upload = self.cleaned_data["file"]
        try:
            self.cycle = parse_cycle_csv(form_text(upload), name=self.data.get("name") or "cycle")
        except CycleError as exc:
            raise ValidationError(str(exc)) from None
        return upload

    def clean(self):
        cleaned = super().clean()
        self.clean_project_choice()
        return cleaned

    def save(self) -> DriveCycle:
        row = DriveCycle(
            name=self.cleaned_data["name"],
            description=self.cleaned_data["description"],
            project=self.cleaned_data["project"],
            **cycle_values(self.cycle),
        )
        row.full_clean()
        row.save()
        return row


class CycleRunForm(ArchitectureJobForm):
    """Run an architecture of the cycle's project on the cycle (a shared cycle: any project)."""

    action = "running it"

    architecture = forms.ModelChoiceField(
        queryset=Architecture.objects.order_by("name").select_related("project")
    )
    strategy = strategy_field()
    regen = forms.ChoiceField(choices=REGEN_OR_SPEC, required=False, label="Regen")

    def __init__(self, *args, user, cycle: DriveCycle, **kwargs):
        super().__init__(*args, user=user, **kwargs)
        self.cycle = cycle

    def clean_architecture(self):
        architecture = super().clean_architecture()
        project = self.cycle.project_id
        if project is not None and access.project_id_of(architecture) != project:
            raise ValidationError(
                f"the cycle belongs to project {self.cycle.project}: choose one of its "
                "architectures"
            )
        return architecture

    def clean_regen(self):
        return regen_value(self.cleaned_data["regen"])


# ---------------------------------------------------------------------------------------------
# Drive units, bodies and batteries: one edit form per kind, built from the model's columns and
# simcore.spec.SCHEMA (labels with the unit of each key, help with its bounds and default). The
# model's validation (its columns' bounds, then simcore's parse_spec) reports on the field at
# fault; a spec key without a column of its own is kept in ``extra``.


def json_text(value: Any) -> str:
    """JSON for a text area: an object one key a line, each value on one line."""
    if isinstance(value, dict) and value:
        lines = [
            f"  {json.dumps(k)}: {json.dumps(v, ensure_ascii=False)}" for k, v in value.items()
        ]
        return "{\n" + ",\n".join(lines) + "\n}"
    return json.dumps(value, ensure_ascii=False)


class SpecNumberInput(forms.NumberInput):
    """A number as it was given: 230, not 230.0 (the full precision of any other value)."""

    def __init__(self, attrs=None):
        super().__init__({"step": "any", **(attrs or {})})

    def format_value(self, value):
        if isinstance(value, float):
            return input_number(value)
        return super().format_value(value)


def text_rows(text: str, most: int = 14) -> int:
    """Rows of a text area that shows ``text`` whole (2 at least, ``most`` at most)."""
    lines = (text or "").split("\n")
    return max(2, min(most, sum(1 + len(line) // 70 for line in lines)))


class SpecObjectField(forms.JSONField):
    """A nested spec object as JSON text; bad JSON is reported with its line and column."""

    def __init__(self, **kwargs):
        kwargs.setdefault("widget", forms.Textarea(attrs={"rows": 4, "spellcheck": "false"}))
        super().__init__(**kwargs)

    def to_python(self, value):
        if isinstance(value, str) and value.strip():
            try:
                json.loads(value)
            except json.JSONDecodeError as exc:
                raise ValidationError(
                    f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})",
                    code="invalid",
                ) from None
        return super().to_python(value)

    def prepare_value(self, value):
        if isinstance(value, forms.fields.InvalidJSONInput):
            return value
        return "" if value is None else json_text(value)


class NotesField(forms.CharField):
    """The spec's ``notes``: plain text, or a JSON object (a note per key)."""

    def __init__(self, **kwargs):
        kwargs.pop("encoder", None)  # given to every form field of a model's JSONField
        kwargs.pop("decoder", None)
        kwargs.setdefault("widget", forms.Textarea(attrs={"rows": 2}))
        kwargs.setdefault("required", False)
        super().__init__(**kwargs)

    def prepare_value(self, value):
        if isinstance(value, dict):
            return json_text(value)
        return value

    def to_python(self, value):
        text = super().to_python(value)
        if not text:
            return None
        if text.lstrip().startswith("{"):
            try:
                parsed = json.loads(text)
            except json.JSONDecodeError as exc:
                raise ValidationError(
                    f"starts with {{ but is not a JSON object (line {exc.lineno}, column "
                    f"{exc.colno}: {exc.msg}); write plain text or an object"
                ) from None
            if isinstance(parsed, dict):
                return parsed
        return text

    def has_changed(self, initial, data):
        return self.to_python(data) != initial


def extra_spec_keys(model: type[SpecFragmentModel]) -> list[str]:
    """The schema keys of the part without a column of their own (kept in ``extra``)."""
    children = SCHEMA[SECTIONS[model.spec_section]].children
    columns = {f.name for f in model._meta.get_fields()}
    return [key for key in children if key not in columns and key != "axle"]


def _object_widget(f) -> forms.Textarea:
    """A text area whose placeholder names the object's keys."""
    keys = ", ".join(f.children)
    return forms.Textarea(attrs={"rows": 2, "spellcheck": "false", "placeholder": f"keys: {keys}"})


def _extra_key_field(section: str, key: str) -> forms.Field:
    """A form field for a schema key kept in ``extra``, from its kind in the schema."""
    f = SCHEMA[SECTIONS[section]].children[key]
    kwargs = {"required": False, "label": spec_label(key), "help_text": spec_help(section, key)}
    if f.kind == "number":
        return forms.FloatField(widget=SpecNumberInput(), **kwargs)
    if f.kind == "string" and f.choices:
        default = f" ({f.default})" if f.default else ""
        choices = [("", f"simcore default{default}"), *((c, c) for c in f.choices)]
        return forms.ChoiceField(choices=choices, **kwargs)
    if f.kind == "object":
        return SpecObjectField(**kwargs, widget=_object_widget(f))
    return forms.CharField(**kwargs)


class LibraryPartForm(ProjectChoiceMixin, forms.ModelForm):
    """A drive unit, body or battery: every column, and the spec keys kept in ``extra`` as
    fields of their own (``extra`` itself is shown only while it holds other keys, which a
    document gave as null). A new part goes to one of the user's projects (``project``)."""

    project_help = "the project the part belongs to"

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        model = self._meta.model
        self.extra_keys = extra_spec_keys(model)
        stored = dict(self.instance.extra or {})
        for key in self.extra_keys:
            self.fields[key] = _extra_key_field(model.spec_section, key)
            self.initial.setdefault(key, stored.pop(key, None))
        # what is left: keys a document gave as null, kept so that it comes back as given
        self.other_extra = stored
        if stored:
            self.initial["extra"] = stored
        else:
            del self.fields["extra"]
        # the spec keys without a column come before the catch-all fields
        tail = [name for name in ("notes", "extra") if name in self.fields]
        order = [name for name in self.fields if name not in tail]
        self.fields = {name: self.fields[name] for name in [*order, *tail]}
        for name, field in self.fields.items():
            if isinstance(field.widget, forms.Textarea):
                shown = self[name].value()
                text = shown if isinstance(shown, str) and shown else ""
                text = text or field.widget.attrs.get("placeholder", "")
                field.widget.attrs["rows"] = text_rows(text)
        if self.instance.pk is None:
            self.setup_project(user)
        else:
            self.single_project = None

    def clean_extra(self):
        extra = self.cleaned_data.get("extra")
        if extra is None:
            return {}
        if not isinstance(extra, dict):
            raise ValidationError("must be a JSON object of spec keys")
        own = [
            key
            for key, value in extra.items()
            if (key in self.fields and value is not None) or key == "notes"
        ]
        if own:
            raise ValidationError(
                f"{', '.join(own)}: has a field of its own on this form; set it there"
            )
        return extra

    def clean(self):
        cleaned = super().clean()
        if self.instance.pk is None:
            project = self.clean_project_choice()
            if project is not None:
                self.instance.project = project
        if "extra" in self.fields and "extra" not in cleaned:
            return cleaned  # its error is reported
        other = dict(cleaned["extra"] if "extra" in self.fields else self.other_extra)
        # a key given as null stays so until its own field gets a value
        for key in [k for k, v in other.items() if v is None and cleaned.get(k) not in (None, "")]:
            del other[key]
        promoted = {
            key: cleaned[key] for key in self.extra_keys if cleaned.get(key) not in (None, "")
        }
        self.instance.extra = {**other, **promoted}
        if "extra" in self.fields:
            cleaned["extra"] = self.instance.extra
        return cleaned

    def _update_errors(self, errors):
        # The model names a spec key kept in ``extra`` only by the field "extra": report the
        # error on that key's own field, or name the key.
        if hasattr(errors, "error_dict") and "extra" in errors.error_dict:
            found = self._extra_spec_error()
            if found is not None:
                key, path, message = found
                del errors.error_dict["extra"]
                if key in self.extra_keys:
                    target, text = key, (f"{path}: {message}" if path else message)
                else:
                    target = "extra" if "extra" in self.fields else NON_FIELD_ERRORS
                    text = f"{key}{'.' if path else ''}{path}: {message}"
                errors.error_dict.setdefault(target, []).append(ValidationError(text))
        super()._update_errors(errors)

    def _extra_spec_error(self) -> tuple[str, str, str] | None:
        """(key kept in extra, path below it, message) of the spec's first error, if the error
        is in such a key."""
        instance = self.instance
        if not isinstance(instance.extra, dict):
            return None
        document, prefix = document_for_fragment(instance.spec_section, instance.to_spec_fragment())
        try:
            parse_spec(document)
        except SpecError as exc:
            key, rest = split_error_path(exc.field, prefix)
            if key in instance.extra:
                return key, rest, exc.message
        return None


def _part_field_texts(model: type[SpecFragmentModel]) -> tuple[dict, dict]:
    labels, help_texts = {}, {}
    keys = set(model.spec_keys())
    for f in model._meta.fields:
        if f.name in keys:
            labels[f.name] = spec_label(f.name)
            help_texts[f.name] = spec_help(model.spec_section, f.name)
    labels["notes"] = "Notes"
    help_texts["notes"] = (
        "provenance: plain text, or a JSON object with a note per key; kept, never used"
    )
    labels["extra"] = "Other spec keys (JSON)"
    help_texts["extra"] = (
        "keys the spec document gave as null (left to simcore), kept so that it comes back as "
        "given; a value in a key's own field replaces its null"
    )
    return labels, help_texts


@cache
def part_form(model: type[SpecFragmentModel]) -> type[LibraryPartForm]:
    """The edit form of one kind of library part."""
    fields = [f.name for f in model._meta.fields if f.editable and f.name not in ("id", "project")]
    objects = [f.name for f in model._meta.fields if isinstance(f, models.JSONField)]
    children = SCHEMA[SECTIONS[model.spec_section]].children
    labels, help_texts = _part_field_texts(model)
    return forms.modelform_factory(
        model,
        form=LibraryPartForm,
        fields=fields,
        field_classes={
            name: NotesField if name == "notes" else SpecObjectField for name in objects
        },
        widgets={
            **{
                f.name: SpecNumberInput()
                for f in model._meta.fields
                if isinstance(f, models.FloatField)
            },
            **{name: _object_widget(children[name]) for name in objects if name in children},
        },
        labels=labels,
        help_texts=help_texts,
    )
