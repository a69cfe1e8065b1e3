"""Requirements and test cases round-trip through CSV and ReqIF: export, import into an empty
database, export again gives the same content; a bad file names its line or element and
writes nothing. The export carries each piece of evidence with its architecture, which import
reads and leaves out, and a file without them imports the same."""

import csv
import os
from io import StringIO
from pathlib import Path

import pytest
import reqif
import xmlschema
from django.core.files.uploadedfile import SimpleUploadedFile
from django.core.management import CommandError, call_command

from requirements_db import interchange
from requirements_db.models import Requirement, TestCase, TestLeg, TestLog, Verification
from requirements_db.requirement_sets import load_requirement_set
from requirements_db.verification import verify_with_run, verify_with_test_log
from tests.members import join
from tests.requirements_factories import architecture_named, succeeded_run

pytestmark = pytest.mark.django_db

MULTI_LINE = (
    "The model reproduces logged drives.\nNCCP <= 1 & >= 0.85 on every signal;\n\tper axle."
)


@pytest.fixture
def api(django_user_model):
    from tests.api.conftest import client_for

    return client_for(join(django_user_model.objects.create_user("planner")))


FIXTURE = (
    Path(__file__).resolve().parents[2] / "fixtures" / "requirements" / "psc_requirements.json"
)


@pytest.fixture
def requirement_set(db):
    """The shipped set and a few rows with the awkward cases: several lines, quotes, markup
    characters, a parent, a validation metric, an identifier with a space."""
    load_requirement_set(FIXTURE)
    parent = Requirement.objects.create(
        identifier="PSC-VAL 001",
        title='Model fidelity "NCCP"',
        text=MULTI_LINE,
        category="performance",
        verification_method="analysis",
        vmodel_level="VIL",
        metric="nccp_min",
        comparator=">=",
        threshold=0.85,
        unit="-",
    )
    child = Requirement.objects.create(
        identifier="PSC-VAL-002",
        title="Battery current",
        text="Current NCCP ≥ 0.9",
        category="performance",
        parent=parent,
    )
    leg = TestLeg.objects.create(
        identifier="TL-VAL", name="Model validation", kind="calibration", order=9
    )
    case = TestCase.objects.create(
        identifier="TC-VAL-001",
        title="Logged drive, UDDS",
        leg=leg,
        required_signals=["battery_current_a", "battery_voltage_v"],
        procedure="Drive UDDS.\nLog at 10 Hz.",
        metric="nccp.battery_current_a",
        comparator=">=",
        threshold=0.9,
    )
    case.requirements.set([parent, child])
    return interchange.export_set()


def empty_database():
    TestCase.objects.all().delete()
    TestLeg.objects.all().delete()
    Requirement.objects.update(parent=None)
    Requirement.objects.all().delete()


def test_csv_round_trips_through_an_empty_database(requirement_set):
    first = interchange.export_text("csv")
    empty_database()
    counts = interchange.import_text(first, "csv")
    assert counts["created"] == (
        len(requirement_set["requirements"])
        + len(requirement_set["test_legs"])
        + len(requirement_set["test_cases"])
    )
    assert interchange.export_text("csv") == first
    assert interchange.export_set() == requirement_set
    assert Requirement.objects.get(identifier="PSC-VAL-002").parent.identifier == "PSC-VAL 001"


def test_reqif_round_trips_through_an_empty_database(requirement_set):
    first = interchange.export_text("reqif")
    empty_database()
    interchange.import_text(first, "reqif")
    assert interchange.export_set() == requirement_set
    again = interchange.export_text("reqif")
    assert interchange.from_reqif(again)[0] == interchange.from_reqif(first)[0] == requirement_set
    text = Requirement.objects.get(identifier="PSC-VAL 001").text
    assert (
        text
        == "The model reproduces logged drives.\nNCCP <= 1 & >= 0.85 on every signal;\n\tper axle."
    )
    case = TestCase.objects.get(identifier="TC-VAL-001")
    assert sorted(case.requirements.values_list("identifier", flat=True)) == [
        "PSC-VAL 001",
        "PSC-VAL-002",
    ]
    assert (case.leg.identifier, case.threshold) == ("TL-VAL", 0.9)


def reqif_schema_errors(tmp_path) -> list:
    path = tmp_path / "export.reqif"
    path.write_text(interchange.export_text("reqif"), encoding="utf-8")
    root = reqif.PATH_TO_REQIF_ROOT
    here = os.getcwd()
    os.chdir(root)  # the schema's imports are found relative to the package
    try:
        schema = xmlschema.XMLSchema(os.path.join(root, "reqif", "reqif_schema", "reqif.xsd"))
    finally:
        os.chdir(here)
    return list(schema.iter_errors(str(path)))


def test_the_reqif_export_is_valid_against_the_reqif_schema(requirement_set, tmp_path):
    assert reqif_schema_errors(tmp_path) == []


def bad_csv(row_index: int, column: str, value: str) -> tuple[str, int]:
    """The export with one cell changed, and the line that row starts on."""
    reader = csv.reader(StringIO(interchange.export_text("csv")))
    rows, starts, start = [], [], 1
    for row in reader:
        rows.append(row)
        starts.append(start)
        start = reader.line_num + 1
    rows[row_index][rows[0].index(column)] = value
    out = StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue(), starts[row_index]


@pytest.mark.parametrize(
    ("row", "column", "value", "words"),
    [
        (2, "category", "marketing", "category"),
        (3, "parent", "PSC-NOPE", "no requirement 'PSC-NOPE'"),
        (-1, "leg", "TL-NOPE", "no test leg 'TL-NOPE'"),
        (-2, "threshold", "lots", "not a number"),
        (1, "type", "wish", "type must be one of"),
    ],
)
def test_a_bad_csv_line_is_named_and_nothing_is_written(requirement_set, row, column, value, words):
    text, line = bad_csv(row, column, value)
    Requirement.objects.filter(identifier="PSC-VAL-002").update(title="changed here")
    before = interchange.export_set()
    with pytest.raises(interchange.RequirementSetError) as caught:
        interchange.import_text(text, "csv")
    assert caught.value.where == f"line {line}" and words in str(caught.value)
    assert interchange.export_set() == before  # the good rows before it were not written


def test_a_bad_reqif_element_is_named_and_nothing_is_written(requirement_set):
    text = interchange.export_text("reqif").replace('THE-VALUE="safety"', 'THE-VALUE="unsafe"', 1)
    before = interchange.export_set()
    with pytest.raises(interchange.RequirementSetError) as caught:
        interchange.import_text(text, "reqif")
    assert caught.value.where.startswith("SPEC-OBJECT evstudy-requirement-")
    assert "category" in str(caught.value)
    assert interchange.export_set() == before
    with pytest.raises(interchange.InterchangeError, match="not a ReqIF document"):
        interchange.import_text("<REQ-IF><broken", "reqif")


def test_the_api_exports_and_imports(requirement_set, api):
    csv_text = api.get("/api/v1/requirements/export/", {"format": "csv"}).content.decode()
    assert csv_text == interchange.export_text("csv")
    reqif_response = api.get("/api/v1/requirements/export/", {"format": "reqif"})
    assert reqif_response["Content-Type"].startswith("application/xml")
    assert interchange.from_reqif(reqif_response.content.decode())[0] == requirement_set
    assert api.get("/api/v1/requirements/export/").json() == requirement_set

    empty_database()
    upload = SimpleUploadedFile("plan.reqif", reqif_response.content)
    response = api.post("/api/v1/requirements/import/", {"file": upload}, format="multipart")
    assert response.status_code == 200, response.content
    assert response.json()["created"] > 0 and interchange.export_set() == requirement_set
    again = api.post(
        "/api/v1/requirements/import/",
        {"file": SimpleUploadedFile("plan.csv", csv_text.encode())},
        format="multipart",
    )
    assert again.json() == {"created": 0, "changed": 0}

    bad, line = bad_csv(2, "category", "marketing")
    refused = api.post(
        "/api/v1/requirements/import/",
        {"file": SimpleUploadedFile("plan.csv", bad.encode())},
        format="multipart",
    )
    assert refused.status_code == 400
    assert refused.json()["file"][0].startswith(f"line {line}: category")


def test_the_commands_export_and_import(requirement_set, tmp_path):
    path = tmp_path / "plan.reqif"
    call_command("export_requirements", "--format", "reqif", "--output", str(path))
    empty_database()
    out = StringIO()
    call_command("import_requirements", str(path), stdout=out)
    assert "changed" in out.getvalue() and interchange.export_set() == requirement_set
    broken = tmp_path / "broken.csv"
    broken.write_text("type,identifier\nwish,X\n")
    with pytest.raises(CommandError, match="line 2"):
        call_command("import_requirements", str(broken))


@pytest.fixture
def evidence(requirement_set):
    """Two pieces of evidence on the shipped IVM-60 test case: Arch 1's run and a test log of
    no architecture."""
    case = TestCase.objects.filter(metric="ivm60_s").order_by("identifier").first()
    run = succeeded_run(architecture_named("Arch 1"), {"ivm60_s": 6.1})
    verify_with_run(case, run)
    verify_with_test_log(case, TestLog.objects.create(name="rig", values={"ivm60_s": 7.0}))
    return case


def test_it_exports_the_architecture_of_each_piece_of_evidence(evidence):
    exported = interchange.export_set()["evidence"]
    assert [(e["test_case"], e["architecture"], e["source"]) for e in exported] == [
        (evidence.identifier, "Arch 1", "run"),
        (evidence.identifier, "", "test_log"),
    ]
    rows = list(csv.DictReader(StringIO(interchange.export_text("csv"))))
    assert [(r["test_case"], r["architecture"]) for r in rows if r["type"] == "evidence"] == [
        (evidence.identifier, "Arch 1"),
        (evidence.identifier, ""),
    ]
    reqif_text = interchange.export_text("reqif")
    assert 'LONG-NAME="evstudy.architecture"' in reqif_text
    assert 'THE-VALUE="Arch 1"' in reqif_text
    # both formats read the evidence back as exported
    assert interchange.from_csv(interchange.export_text("csv"))[0]["evidence"] == exported
    assert interchange.from_reqif(reqif_text)[0]["evidence"] == exported


def test_it_writes_evidence_in_valid_reqif(evidence, tmp_path):
    assert reqif_schema_errors(tmp_path) == []


@pytest.mark.parametrize("file_format", ["csv", "reqif"])
def test_it_imports_an_export_with_evidence_without_making_evidence(evidence, file_format):
    text = interchange.export_text(file_format)
    plan = {k: v for k, v in interchange.export_set().items() if k != "evidence"}
    empty_database()
    interchange.import_text(text, file_format)
    again = interchange.export_set()
    assert again["evidence"] == [] and Verification.objects.count() == 0
    assert {k: v for k, v in again.items() if k != "evidence"} == plan


def test_it_imports_a_file_without_the_evidence_columns(evidence):
    """A file written before evidence was exported (no evidence rows, no architecture column),
    and one whose evidence rows have no architecture column."""
    plan = {k: v for k, v in interchange.export_set().items() if k != "evidence"}
    rows = list(csv.reader(StringIO(interchange.export_text("csv"))))
    header = rows[0]
    evidence_only = ("test_case", "architecture", "source", "measured_value", "verdict")
    old = [c for c in header if c not in (*evidence_only, "judged_at")]
    keep = [header.index(c) for c in old]
    out = StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(old)
    writer.writerows([row[i] for i in keep] for row in rows[1:] if row[0] != "evidence")
    empty_database()
    interchange.import_text(out.getvalue(), "csv")
    assert {k: v for k, v in interchange.export_set().items() if k != "evidence"} == plan

    no_architecture = [c for c in header if c != "architecture"]
    keep = [header.index(c) for c in no_architecture]
    out = StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(no_architecture)
    writer.writerows([row[i] for i in keep] for row in rows[1:])
    data, _ = interchange.from_csv(out.getvalue())
    assert len(data["evidence"]) == 2 and "architecture" not in data["evidence"][0]
    assert interchange.import_text(out.getvalue(), "csv") == {"created": 0, "changed": 0}
