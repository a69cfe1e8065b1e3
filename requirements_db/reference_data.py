"""The shipped reference data: the trade study's fixtures (tradestudy.reference_data) and the
requirement sets under ``fixtures/requirements``, in one transaction; loading twice changes
nothing."""

from __future__ import annotations

from pathlib import Path

from django.db import transaction

from requirements_db.requirement_sets import load_requirement_set
from tradestudy.reference_data import LoadReport, load_trade_study_data


@transaction.atomic
def load_reference_data(fixtures_dir: Path) -> LoadReport:
    """Load everything under ``fixtures_dir``; return how many rows of each kind were written."""
    report = load_trade_study_data(fixtures_dir)
    for path in sorted((fixtures_dir / "requirements").glob("*.json")):
        counts = load_requirement_set(path, actor="load_reference_data")
        report.add("requirements and test cases", counts["created"] + counts["changed"])
    return report
