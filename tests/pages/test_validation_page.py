"""In a real browser: upload a logged drive (made by the model itself with simcore's
synthesise_log), see a bad file's line named next to the file field, watch the validation
finish, see the logged and simulated signals overlaid and the NCCP table, and attach the
validation to a test case, which turns its requirement verified on the dashboard."""

from __future__ import annotations

import pytest

from requirements_db.models import Requirement, TestCase, TestLeg
from tests.logged_drives import log_csv
from tradestudy.models import Architecture, ValidationRun

from .conftest import assert_charts_drawn, shoot

pytestmark = pytest.mark.django_db(transaction=True)

SIGNALS = ("motor_torque_rear_nm", "battery_current_a", "battery_voltage_v", "soc")


def fidelity_case() -> tuple[TestCase, Requirement]:
    leg, _ = TestLeg.objects.get_or_create(
        identifier="TL-VAL", defaults={"name": "Model validation", "kind": "calibration"}
    )
    requirement = Requirement.objects.create(
        identifier="PSC-VAL-901",
        title="Model fidelity on logged drives",
        text="The model reproduces a logged drive: NCCP >= 0.85 on every signal.",
        category="performance",
    )
    case = TestCase.objects.create(
        identifier="TC-VAL-901",
        title="Validation on a logged drive",
        leg=leg,
        metric="nccp_min",
        comparator=">=",
        threshold=0.85,
    )
    case.requirements.set([requirement])
    return case, requirement


def upload(tab, name: str, text: str) -> None:
    tab.set_input_files(
        "#id_file", files=[{"name": name, "mimeType": "text/csv", "buffer": text.encode()}]
    )


def test_it_validates_a_logged_drive_and_verifies_a_requirement(page):
    architecture = Architecture.objects.get(name__startswith="Architecture 2")
    case, requirement = fidelity_case()
    text = log_csv(architecture.to_spec(), SIGNALS, noise={"battery_current_a": 2.0})

    page.goto(f"{page.base}/validations/new/")
    page.select_option("#id_architecture", str(architecture.pk))
    lines = text.split("\n")
    lines[5] = "12.0,not-a-speed,0.0" + ",1.0" * len(SIGNALS)
    upload(page, "broken.csv", "\n".join(lines))
    page.click("#validation-form button[type=submit]")
    error = page.locator("#field-file .error").inner_text()
    assert "line 6" in error, error
    assert not ValidationRun.objects.exists()
    shoot(page, "validation-form-errors")

    page.select_option("#id_architecture", str(architecture.pk))
    upload(page, "drive.csv", text)
    page.select_option("#id_regen", "on")
    page.click("#validation-form button[type=submit]")
    page.wait_for_url("**/validations/*/")
    counts = assert_charts_drawn(page, {"chart-speed", *(f"chart-{s}" for s in SIGNALS)})
    assert all(n >= 1 for n in counts.values())
    assert page.locator("#chart-soc .trace").count() == 2  # logged and simulated
    job = ValidationRun.objects.get()
    assert job.status == "succeeded", job.error
    rows = page.locator("#signal-table tr[data-signal]")
    assert rows.count() == len(SIGNALS)
    for signal in SIGNALS:
        nccp = float(page.inner_text(f"#signal-table tr[data-signal={signal}] .nccp"))
        assert 0.85 < nccp <= 1.0, (signal, nccp)
    shoot(page, "validation")

    page.select_option("#id_test_case", str(case.pk))
    page.click("#attach-form button[type=submit]")
    page.wait_for_selector("#evidence")
    assert "TC-VAL-901: passed" in page.inner_text(".messages")
    assert case.verifications.get().validation_id == job.pk

    page.goto(f"{page.base}/requirements/?q=PSC-VAL-901")
    status = page.inner_text("tr[data-identifier=PSC-VAL-901] .req-status")
    assert status == "Verified"
    shoot(page, "validation-requirement-verified")

    page.goto(f"{page.base}/validations/")
    assert page.locator("table.validations tr").count() == 2
