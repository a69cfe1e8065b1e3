"""Requirements and the test plan in and out as CSV and as ReqIF (the Requirements Interchange
Format other requirement tools such as DOORS, Polarion or Jama exchange).

Both carry the same content, the requirement-set dict that fixtures/requirements/*.json holds
(``requirements``, ``test_legs``, ``test_cases``): identifiers, titles, text, category, parent,
verification method, V-model level, metric, comparator, threshold and unit; each test leg; each
test case with its leg, the requirements it verifies, its signals, procedure and criterion.
Importing applies that dict with requirements_db.requirement_sets.apply_requirement_set: keyed by
identifier, all or nothing, an error naming the CSV line or the ReqIF element at fault.

The export also carries the set's evidence (``evidence``): each piece with its test case, the
architecture it was judged on (empty for a scenario verdict or a test log of no architecture),
its source, criterion, measured value, verdict and time. Evidence is a record of what was
judged: importing reads it and leaves it out (a verdict is only ever computed in the app, from a
run, a test log, a validation or a scenario), and a file without evidence, or whose evidence has
no architecture column or attribute, imports the same.

CSV: one file, one row per item, its kind in the ``type`` column (``requirement``,
``test_leg``, ``test_case``, ``evidence``; an evidence row's ``identifier`` is its id in the
exporting database, its architecture in the ``architecture`` column); lists
(``requirements``, ``required_signals``) are joined with ``;``; an empty cell is an empty value
(no threshold, no parent).

ReqIF 1.2 (written and read with the ``reqif`` package): four SPEC-OBJECT-TYPEs (Requirement,
Test leg, Test case, Evidence) whose attributes are strings named after the fields
(ReqIF.ForeignID for the identifier, ReqIF.Name for the title, ReqIF.Text for the text or
description, and ``evstudy.<field>`` for the rest); a SPECIFICATION "Requirements" whose
hierarchy is the parent tree; a SPECIFICATION "Test plan" with each leg and its test cases below
it; and a SPEC-RELATION "Verifies" from each test case to each requirement it verifies. An
Evidence object names its test case and its architecture in the ``evstudy.test_case`` and
``evstudy.architecture`` attributes; it is in no hierarchy.
"""

from __future__ import annotations

import csv
import datetime as dt
import io
import math
import re
from typing import Any

from django.db import transaction
from django.utils import timezone
from reqif.models.error_handling import ReqIFSchemaError, ReqIFXMLParsingError
from reqif.models.reqif_core_content import ReqIFCoreContent
from reqif.models.reqif_data_type import ReqIFDataTypeDefinitionString
from reqif.models.reqif_namespace_info import ReqIFNamespaceInfo
from reqif.models.reqif_req_if_content import ReqIFReqIFContent
from reqif.models.reqif_reqif_header import ReqIFReqIFHeader
from reqif.models.reqif_spec_hierarchy import ReqIFSpecHierarchy
from reqif.models.reqif_spec_object import ReqIFSpecObject, SpecObjectAttribute
from reqif.models.reqif_spec_object_type import ReqIFSpecObjectType, SpecAttributeDefinition
from reqif.models.reqif_spec_relation import ReqIFSpecRelation
from reqif.models.reqif_spec_relation_type import ReqIFSpecRelationType
from reqif.models.reqif_specification import ReqIFSpecification
from reqif.models.reqif_specification_type import ReqIFSpecificationType
from reqif.models.reqif_types import SpecObjectAttributeType
from reqif.object_lookup import ReqIFObjectLookup
from reqif.parser import ReqIFParser
from reqif.reqif_bundle import ReqIFBundle
from reqif.unparser import ReqIFUnparser

from requirements_db.models import Requirement, TestCase, TestLeg, Verification
from requirements_db.requirement_sets import (
    REQUIREMENT_FIELDS,
    TEST_CASE_FIELDS,
    TEST_LEG_FIELDS,
    RequirementSetError,
    apply_requirement_set,
)

FORMATS = ("csv", "reqif")
LIST_FIELDS = ("requirements", "required_signals")
NUMBER_FIELDS = {"threshold": float, "order": int, "measured_value": float}
# numbers an empty cell leaves unset (an empty order is 0)
OPTIONAL_NUMBERS = ("threshold", "measured_value")
KIND_OF_TYPE = {
    "requirement": "requirements",
    "test_leg": "test_legs",
    "test_case": "test_cases",
    "evidence": "evidence",
}
# what an evidence item holds besides its identifier
EVIDENCE_FIELDS = (
    "test_case",
    "architecture",
    "source",
    "scenario",
    "metric",
    "comparator",
    "threshold",
    "unit",
    "measured_value",
    "verdict",
    "judged_at",
)


class InterchangeError(RequirementSetError):
    """An interchange file that cannot be read or applied; ``where`` names the line or
    element."""


# ---------------------------------------------------------------------------------------------
# The requirement set of the database


def export_set(project: Any = None) -> dict[str, list[dict[str, Any]]]:
    """Every requirement, test leg and test case (of ``project``, an id, when given) as a
    requirement-set dict, in a fixed order."""

    def of(model: type) -> Any:
        rows = model.objects.all()
        return rows if project is None else rows.filter(**{model.project_path: project})

    requirements = []
    for req in of(Requirement).select_related("parent").order_by("identifier"):
        item = {"identifier": req.identifier, "parent": req.parent.identifier if req.parent else ""}
        item.update({name: getattr(req, name) for name in REQUIREMENT_FIELDS})
        requirements.append(item)
    legs = [
        {"identifier": leg.identifier, **{name: getattr(leg, name) for name in TEST_LEG_FIELDS}}
        for leg in of(TestLeg).order_by("order", "identifier")
    ]
    cases = []
    for case in (
        of(TestCase).select_related("leg").prefetch_related("requirements").order_by("identifier")
    ):
        item = {
            "identifier": case.identifier,
            "leg": case.leg.identifier,
            "requirements": sorted(r.identifier for r in case.requirements.all()),
        }
        item.update({name: getattr(case, name) for name in TEST_CASE_FIELDS})
        item["required_signals"] = list(item["required_signals"] or [])
        cases.append(item)
    return {
        "requirements": requirements,
        "test_legs": legs,
        "test_cases": cases,
        "evidence": export_evidence(project),
    }


def export_evidence(project: Any = None) -> list[dict[str, Any]]:
    """Every piece of evidence (of ``project``, an id, when given), by test case and then
    oldest first, each naming the architecture it was judged on ("" for none)."""
    rows = Verification.objects.select_related("test_case", "architecture")
    if project is not None:
        rows = rows.filter(**{Verification.project_path: project})
    evidence = []
    for verification in rows.order_by("test_case__identifier", "judged_at", "id"):
        architecture = verification.architecture
        evidence.append(
            {
                "identifier": str(verification.pk),
                "test_case": verification.test_case.identifier,
                "architecture": architecture.name if architecture is not None else "",
                "source": verification.source,
                "scenario": verification.scenario,
                "metric": verification.metric,
                "comparator": verification.comparator,
                "threshold": verification.threshold,
                "unit": verification.unit,
                "measured_value": verification.measured_value,
                "verdict": verification.verdict,
                "judged_at": verification.judged_at.astimezone(dt.UTC).isoformat(),
            }
        )
    return evidence


@transaction.atomic
def import_set(
    data: dict, *, where: Any = None, user: Any = None, actor: str = "", project: Any = None
) -> dict:
    """Apply an interchange requirement set (all or nothing) to ``project``; the change
    counts. Its evidence is not applied (see the module's docstring)."""
    return apply_requirement_set(
        data, actor=actor or "import", user=user, where=where, project=project
    )


# ---------------------------------------------------------------------------------------------
# CSV

CSV_COLUMNS = (
    "type",
    "identifier",
    "title",
    "name",
    "text",
    "description",
    "category",
    "parent",
    "verification_method",
    "vmodel_level",
    "kind",
    "order",
    "leg",
    "requirements",
    "required_signals",
    "procedure",
    "post_processing",
    "passing_criteria",
    "test",
    "scenario",
    "metric",
    "comparator",
    "threshold",
    "unit",
    "test_case",
    "architecture",
    "source",
    "measured_value",
    "verdict",
    "judged_at",
)
_CSV_FIELDS = {
    "requirement": ("identifier", "parent", *REQUIREMENT_FIELDS),
    "test_leg": ("identifier", *TEST_LEG_FIELDS),
    "test_case": ("identifier", "leg", "requirements", *TEST_CASE_FIELDS),
    "evidence": ("identifier", *EVIDENCE_FIELDS),
}


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, list):
        return ";".join(value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def csv_rows(data: dict) -> list[list[str]]:
    """The CSV rows of a requirement set (one per item), in CSV_COLUMNS order."""
    rows = []
    for kind_type, kind in KIND_OF_TYPE.items():
        for item in data.get(kind, []):
            row = {"type": kind_type, **{k: _cell(v) for k, v in item.items()}}
            rows.append([row.get(column, "") for column in CSV_COLUMNS])
    return rows


def to_csv(data: dict) -> str:
    """The CSV text of a requirement set."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    writer.writerows(csv_rows(data))
    return buffer.getvalue()


def _value(name: str, cell: str, where: str) -> Any:
    if name in LIST_FIELDS:
        return [part.strip() for part in cell.split(";") if part.strip()]
    if name in NUMBER_FIELDS:
        if cell.strip() == "":
            return None if name in OPTIONAL_NUMBERS else 0
        try:
            number = NUMBER_FIELDS[name](cell)
        except ValueError:
            raise InterchangeError(where, f"{name}: {cell!r} is not a number") from None
        if isinstance(number, float) and not math.isfinite(number):
            raise InterchangeError(where, f"{name}: {cell!r} is not a finite number")
        return number
    return cell


def from_csv(text: str) -> tuple[dict, dict[tuple[str, int], str]]:
    """A requirement set from CSV text, and where each item came from (``line 4``)."""
    if "\x00" in text:
        raise InterchangeError("file", "must not contain NUL characters")
    reader = csv.reader(io.StringIO(text))
    try:
        header = [cell.strip() for cell in next(reader)]
    except StopIteration:
        raise InterchangeError("line 1", "the file is empty") from None
    except csv.Error as exc:
        raise InterchangeError("line 1", f"not CSV ({exc})") from None
    for column in ("type", "identifier"):
        if column not in header:
            raise InterchangeError("line 1", f"the header has no {column} column")
    unknown = [c for c in header if c not in CSV_COLUMNS]
    if unknown:
        raise InterchangeError("line 1", f"unknown column {unknown[0]!r}")
    data: dict[str, list] = {kind: [] for kind in KIND_OF_TYPE.values()}
    lines: dict[tuple[str, int], str] = {}
    rows = []  # (the line a row starts on, its cells): a quoted cell may span lines
    try:
        start = reader.line_num + 1
        for row in reader:
            rows.append((start, row))
            start = reader.line_num + 1
    except csv.Error as exc:
        raise InterchangeError(f"line {reader.line_num}", f"not CSV ({exc})") from None
    for line, row in rows:
        if not any(cell.strip() for cell in row):
            continue
        where = f"line {line}"
        if len(row) != len(header):
            raise InterchangeError(where, f"has {len(row)} cells, the header {len(header)}")
        cells = dict(zip(header, row))
        kind_type = cells["type"].strip()
        if kind_type not in KIND_OF_TYPE:
            raise InterchangeError(where, f"type must be one of {', '.join(KIND_OF_TYPE)}")
        if not cells["identifier"].strip():
            raise InterchangeError(where, "identifier: is empty")
        item = {
            name: _value(name, cells[name], where)
            for name in _CSV_FIELDS[kind_type]
            if name in cells
        }
        item["identifier"] = item["identifier"].strip()
        kind = KIND_OF_TYPE[kind_type]
        lines[(kind, len(data[kind]))] = where
        data[kind].append(item)
    return data, lines


# ---------------------------------------------------------------------------------------------
# ReqIF


STRING_TYPE = "evstudy-string"
OBJECT_TYPES = {
    "requirements": ("evstudy-type-requirement", "Requirement"),
    "test_legs": ("evstudy-type-test-leg", "Test leg"),
    "test_cases": ("evstudy-type-test-case", "Test case"),
    "evidence": ("evstudy-type-evidence", "Evidence"),
}
RELATION_TYPE = "evstudy-type-verifies"
SPECIFICATION_TYPE = "evstudy-type-specification"
SPECIFICATIONS = {"requirements": "evstudy-requirements", "test_plan": "evstudy-test-plan"}
# field -> the attribute's LONG-NAME (the standard ReqIF names where one fits)
STANDARD_NAMES = {"identifier": "ReqIF.ForeignID", "title": "ReqIF.Name", "name": "ReqIF.Name"}
TEXT_FIELD = {
    "requirements": "text",
    "test_legs": "description",
    "test_cases": "description",
    "evidence": None,
}
# what each object type carries as attributes (the hierarchy and the relations carry the rest)
REQIF_FIELDS = {
    "requirements": ("identifier", *REQUIREMENT_FIELDS),
    "test_legs": ("identifier", *TEST_LEG_FIELDS),
    "test_cases": ("identifier", *TEST_CASE_FIELDS),
    "evidence": ("identifier", *EVIDENCE_FIELDS),
}
MAX_STRING = 1_000_000


def _long_name(kind: str, field: str) -> str:
    if field == TEXT_FIELD[kind]:
        return "ReqIF.Text"
    return STANDARD_NAMES.get(field, f"evstudy.{field}")


def _definition_id(kind: str, field: str) -> str:
    return f"{OBJECT_TYPES[kind][0]}-{field}"


def _object_id(kind: str, identifier: str, taken: set[str]) -> str:
    """An xsd:ID from a domain identifier (which may hold spaces), unique in the file."""
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", identifier)
    base = f"evstudy-{kind.rstrip('s').replace('_', '-')}-{safe}"
    name, n = base, 2
    while name in taken:
        name, n = f"{base}-{n}", n + 1
    taken.add(name)
    return name


def _text(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, list):
        return ";".join(value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def to_reqif(data: dict, *, title: str = "evstudy requirements and test plan") -> str:
    """ReqIF XML of a requirement set."""
    string = SpecObjectAttributeType.STRING
    now = timezone.now().astimezone(dt.UTC).strftime("%Y-%m-%dT%H:%M:%S.000+00:00")
    spec_types: list = []
    for kind, (type_id, type_name) in OBJECT_TYPES.items():
        definitions = [
            SpecAttributeDefinition(
                attribute_type=string,
                identifier=_definition_id(kind, field),
                datatype_definition=STRING_TYPE,
                last_change=now,
                long_name=_long_name(kind, field),
            )
            for field in REQIF_FIELDS[kind]
        ]
        spec_types.append(
            ReqIFSpecObjectType(
                identifier=type_id,
                last_change=now,
                long_name=type_name,
                attribute_definitions=definitions,
            )
        )
    spec_types.append(
        ReqIFSpecRelationType(identifier=RELATION_TYPE, last_change=now, long_name="Verifies")
    )
    spec_types.append(
        ReqIFSpecificationType(
            identifier=SPECIFICATION_TYPE, last_change=now, long_name="evstudy specification"
        )
    )

    taken: set[str] = set()
    ids: dict[tuple[str, str], str] = {}
    objects = []
    for kind in OBJECT_TYPES:
        for item in data.get(kind, []):
            object_id = _object_id(kind, item["identifier"], taken)
            ids[(kind, item["identifier"])] = object_id
            objects.append(
                ReqIFSpecObject(
                    identifier=object_id,
                    attributes=[
                        SpecObjectAttribute(
                            attribute_type=string,
                            definition_ref=_definition_id(kind, field),
                            value=_text(item.get(field)),
                        )
                        for field in REQIF_FIELDS[kind]
                    ],
                    spec_object_type=OBJECT_TYPES[kind][0],
                    last_change=now,
                )
            )
    relations = []
    for case in data.get("test_cases", []):
        for requirement in case.get("requirements", []):
            source = ids[("test_cases", case["identifier"])]
            target = ids.get(("requirements", requirement))
            if target is None:
                continue  # a link to a requirement outside the set cannot be written
            relations.append(
                ReqIFSpecRelation(
                    identifier=_object_id("verifies", f"{case['identifier']}-{requirement}", taken),
                    relation_type_ref=RELATION_TYPE,
                    source=source,
                    target=target,
                    last_change=now,
                )
            )

    def hierarchy(kind: str, identifier: str, level: int, children: list) -> Any:
        return ReqIFSpecHierarchy(
            identifier=_object_id("hierarchy", f"{kind}-{identifier}", taken),
            spec_object=ids[(kind, identifier)],
            level=level,
            children=children or None,
            last_change=now,
        )

    by_parent: dict[str, list[str]] = {}
    known = {item["identifier"] for item in data.get("requirements", [])}
    for item in data.get("requirements", []):
        parent = item.get("parent") or ""
        by_parent.setdefault(parent if parent in known else "", []).append(item["identifier"])

    def tree(identifier: str, level: int, seen: frozenset) -> Any:
        children = [
            tree(child, level + 1, seen | {child})
            for child in by_parent.get(identifier, [])
            if child not in seen
        ]
        return hierarchy("requirements", identifier, level, children)

    requirement_roots = [tree(i, 1, frozenset({i})) for i in by_parent.get("", [])]
    cases_by_leg: dict[str, list[str]] = {}
    for case in data.get("test_cases", []):
        cases_by_leg.setdefault(case.get("leg", ""), []).append(case["identifier"])
    plan_roots = [
        hierarchy(
            "test_legs",
            leg["identifier"],
            1,
            [hierarchy("test_cases", c, 2, []) for c in cases_by_leg.get(leg["identifier"], [])],
        )
        for leg in data.get("test_legs", [])
    ]
    specifications = [
        ReqIFSpecification(
            identifier=SPECIFICATIONS["requirements"],
            last_change=now,
            long_name="Requirements",
            specification_type=SPECIFICATION_TYPE,
            children=requirement_roots,
        ),
        ReqIFSpecification(
            identifier=SPECIFICATIONS["test_plan"],
            last_change=now,
            long_name="Test plan",
            specification_type=SPECIFICATION_TYPE,
            children=plan_roots,
        ),
    ]
    content = ReqIFReqIFContent(
        data_types=[
            ReqIFDataTypeDefinitionString(
                identifier=STRING_TYPE,
                last_change=now,
                long_name="String",
                max_length=str(MAX_STRING),
            )
        ],
        spec_types=spec_types,
        spec_objects=objects,
        spec_relations=relations,
        specifications=specifications,
    )
    bundle = ReqIFBundle(
        namespace_info=ReqIFNamespaceInfo.create_default(),
        req_if_header=ReqIFReqIFHeader(
            identifier="evstudy-requirements-export",
            creation_time=now,
            req_if_tool_id="evstudy",
            req_if_version="1.0",
            source_tool_id="evstudy",
            title=title,
        ),
        core_content=ReqIFCoreContent(req_if_content=content),
        tool_extensions_tag_exists=False,
        lookup=ReqIFObjectLookup(
            data_types_lookup={},
            spec_types_lookup={},
            spec_objects_lookup={},
            spec_relations_parent_lookup={},
        ),
        exceptions=[],
    )
    return _keep_line_breaks(ReqIFUnparser.unparse(bundle))


def _keep_line_breaks(xml: str) -> str:
    """Write line breaks inside THE-VALUE attributes as character references.

    An XML parser turns a literal line break in an attribute into a space, so multi-line text
    would come back on one line; the values are already escaped (no raw quote inside), so the
    attribute's extent is unambiguous.
    """

    def encode(match: re.Match) -> str:
        value = match.group(1).replace("\r", "&#13;").replace("\n", "&#10;").replace("\t", "&#9;")
        return f'THE-VALUE="{value}"'

    return re.sub(r'THE-VALUE="([^"]*)"', encode, xml)


def from_reqif(text: str) -> tuple[dict, dict[tuple[str, int], str]]:
    """A requirement set from ReqIF XML (as to_reqif writes it, or another tool's export using
    the same type and attribute names), and where each item came from (the SPEC-OBJECT)."""
    if "\x00" in text:
        raise InterchangeError("file", "must not contain NUL characters")
    try:
        bundle = ReqIFParser.parse_from_string(text)
    except (ReqIFXMLParsingError, ReqIFSchemaError) as exc:
        raise InterchangeError("file", f"not a ReqIF document ({exc})") from None
    except Exception as exc:  # the parser asserts on some malformed input
        raise InterchangeError("file", f"not a ReqIF document ({exc.__class__.__name__})") from None
    content = bundle.core_content.req_if_content if bundle.core_content else None
    if content is None:
        raise InterchangeError("file", "has no REQ-IF-CONTENT")
    kind_of_type = {type_id: kind for kind, (type_id, _) in OBJECT_TYPES.items()}
    # attribute definition -> field, found by the type's attributes' LONG-NAMEs
    fields: dict[str, tuple[str, str]] = {}
    for spec_type in content.spec_types or []:
        kind = kind_of_type.get(spec_type.identifier) or {
            name: k for k, (_, name) in OBJECT_TYPES.items()
        }.get(getattr(spec_type, "long_name", None))
        if kind is None or not hasattr(spec_type, "attribute_definitions"):
            continue
        kind_of_type[spec_type.identifier] = kind
        names = {_long_name(kind, field): field for field in REQIF_FIELDS[kind]}
        for definition in spec_type.attribute_definitions or []:
            field = names.get(definition.long_name)
            if field is not None:
                fields[definition.identifier] = (kind, field)
    data: dict[str, list] = {kind: [] for kind in OBJECT_TYPES}
    located: dict[tuple[str, int], str] = {}
    identifier_of: dict[str, tuple[str, str]] = {}
    for spec_object in content.spec_objects or []:
        kind = kind_of_type.get(spec_object.spec_object_type)
        where = f"SPEC-OBJECT {spec_object.identifier}"
        if kind is None:
            raise InterchangeError(where, f"unknown type {spec_object.spec_object_type!r}")
        item: dict[str, Any] = {}
        for attribute in spec_object.attributes:
            known = fields.get(attribute.definition_ref)
            if known is None or known[0] != kind:
                continue
            value = attribute.value if isinstance(attribute.value, str) else ""
            item[known[1]] = _value(known[1], value, where)
        if not item.get("identifier"):
            raise InterchangeError(where, "has no ReqIF.ForeignID (the identifier)")
        if kind == "requirements":
            item["parent"] = ""
        if kind == "test_cases":
            item["requirements"] = []
            item["leg"] = ""
        identifier_of[spec_object.identifier] = (kind, item["identifier"])
        located[(kind, len(data[kind]))] = where
        data[kind].append(item)
    index = {(kind, item["identifier"]): item for kind in data for item in data[kind]}

    def walk(nodes: list, parent: tuple[str, str] | None) -> None:
        for node in nodes or []:
            ref = identifier_of.get(node.spec_object)
            if ref is None:
                raise InterchangeError(
                    f"SPEC-HIERARCHY {node.identifier}", f"no SPEC-OBJECT {node.spec_object}"
                )
            item = index[ref]
            if parent is not None and ref[0] == "requirements" and parent[0] == "requirements":
                item["parent"] = parent[1]
            if parent is not None and ref[0] == "test_cases" and parent[0] == "test_legs":
                item["leg"] = parent[1]
            walk(node.children, ref)

    for specification in content.specifications or []:
        walk(specification.children, None)
    for relation in content.spec_relations or []:
        source = identifier_of.get(relation.source)
        target = identifier_of.get(relation.target)
        where = f"SPEC-RELATION {relation.identifier}"
        if source is None or target is None:
            raise InterchangeError(where, "names a SPEC-OBJECT that is not in the file")
        if source[0] == "test_cases" and target[0] == "requirements":
            index[source]["requirements"].append(target[1])
    for item in data["test_cases"]:
        item["requirements"] = sorted(set(item["requirements"]))
    return data, located


# ---------------------------------------------------------------------------------------------
# Files


def export_text(format_: str, project: Any = None) -> str:
    """The database's (or one project's) requirement set as CSV or ReqIF text."""
    data = export_set(project)
    return to_csv(data) if format_ == "csv" else to_reqif(data)


def import_text(
    text: str, format_: str, *, user: Any = None, actor: str = "", project: Any = None
) -> dict:
    """Read and apply a CSV or ReqIF file to ``project``, all or nothing; InterchangeError
    names the line or element at fault."""
    data, located = from_csv(text) if format_ == "csv" else from_reqif(text)
    return import_set(
        data,
        where=lambda kind, index: located.get((kind, index), f"{kind}[{index}]"),
        user=user,
        actor=actor,
        project=project,
    )


def guess_format(file_name: str, text: str) -> str:
    """``reqif`` for a .reqif file or XML text, else ``csv``."""
    if file_name.lower().endswith(".reqif") or text.lstrip().startswith("<"):
        return "reqif"
    return "csv"
