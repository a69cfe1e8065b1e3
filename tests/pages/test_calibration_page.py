"""In a real browser: import a FASTSim 3 vehicle on the new-architecture page (a bad file's
error next to the file field), then calibrate an architecture to a measured cycle result from
the calibration form, watch it finish, and follow the link comparing the calibrated version
with the original."""

from __future__ import annotations

from pathlib import Path

import pytest

from tradestudy.models import Architecture, CalibrationJob

from .conftest import shoot

pytestmark = pytest.mark.django_db(transaction=True)

BOLT = Path(__file__).resolve().parents[2] / "fixtures" / "fastsim" / "2020_chevrolet_bolt_ev.yaml"


def test_it_imports_a_fastsim_vehicle_and_calibrates_an_architecture(page):
    page.goto(f"{page.base}/architectures/new/")
    page.set_input_files(
        "#fastsim-form input[name=file]",
        files=[{"name": "bad.yaml", "mimeType": "text/yaml", "buffer": b"name: [unclosed"}],
    )
    page.click("#fastsim-form button[type=submit]")
    assert page.locator("#fastsim-form #field-file .error").count() == 1
    page.set_input_files("#fastsim-form input[name=file]", str(BOLT))
    page.fill("#fastsim-form input[name=name]", "Bolt from FASTSim")
    page.click("#fastsim-form button[type=submit]")
    page.wait_for_url("**/studies/new/**")
    assert "imported from FASTSim" in page.inner_text(".messages")
    assert Architecture.objects.filter(name="Bolt from FASTSim").exists()

    original = Architecture.objects.get(name__startswith="Architecture 2")
    page.goto(f"{page.base}/calibrations/new/")
    page.select_option("#id_architecture", str(original.pk))
    page.check("#calibration-form input[name=parameters][value='battery.auxiliary_load_w']")
    page.fill("#id_bounds", "battery.auxiliary_load_w 0 3000")
    page.fill("#id_max_nfev", "15")
    page.select_option("#id_measured-0-test", "udds")
    page.select_option("#id_measured-0-metric", "energy_kwh_per_100mi")
    page.click("#calibration-form button[type=submit]")
    assert page.locator("#field-measured-0-value .error").count() == 1
    shoot(page, "calibration-form-errors")
    page.fill("#id_measured-0-value", "24")
    page.fill("#id_measured-0-sigma", "0.1")
    page.click("#calibration-form button[type=submit]")
    page.wait_for_url("**/calibrations/*/")
    page.wait_for_selector("#fitted-table", timeout=120_000)
    job = CalibrationJob.objects.get()
    assert job.status == "succeeded", job.error
    assert page.locator("#correlation-table tr").count() == 2
    assert page.locator("#target-table tr").count() == 2
    shoot(page, "calibration")
    page.click("#calibrated a:has-text('compare with')")
    page.wait_for_url("**/architectures/compare/**")
    assert job.calibrated_architecture.name in page.inner_text("main")
