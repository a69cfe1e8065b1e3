"""Load the shipped reference data (fixtures/) into the database, idempotently.

Drive cycles, the reference vehicles and candidate architectures (which also fill the library
of bodies, batteries and drive units), a generic drive unit, the PSC requirement set and test
plan, the RPN risk matrix, the trade-off matrix, the reference study definitions and the shipped
sweep definitions (fixtures/sweeps/, not run: ``manage.py run_sweep``). Each row is
keyed by its natural name and written only when it differs, so a second load changes nothing.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from django.db import transaction

from evstudy.projects.models import default_project
from tradestudy.architectures.services import library_row, load_architecture_file
from tradestudy.library.cycles import load_builtin_cycle
from tradestudy.models import Architecture, DriveUnit, RiskMatrix
from tradestudy.risk.services import load_risk_matrix, load_trade_off_matrix
from tradestudy.studies.services import load_study
from tradestudy.sweeps.services import load_sweep_file

# The library's generic unit: only the peak power is given, so simcore scales the rest from its
# reference unit (see simcore.driveunit).
GENERIC_DRIVE_UNIT = {
    "name": "generic",
    "peak_power_kw": 150,
    "notes": "generic unit: torque, speed, losses and inertia scaled by simcore from peak power",
}


@dataclass
class LoadReport:
    written: dict[str, int] = field(default_factory=dict)

    def add(self, what: str, count: int) -> None:
        self.written[what] = self.written.get(what, 0) + int(count)

    @property
    def total(self) -> int:
        return sum(self.written.values())


def architectures_by_file(vehicles_dir: Path) -> dict[str, Architecture]:
    """The loaded architectures keyed by their spec file's stem (arch1_efad_idm190_awd...)."""
    out = {}
    for path in sorted(vehicles_dir.glob("*.json")):
        name = json.loads(path.read_text(encoding="utf-8"))["name"]
        out[path.stem] = Architecture.objects.get(project=default_project(), name=name)
    return out


@transaction.atomic
def load_trade_study_data(fixtures_dir: Path) -> LoadReport:
    """Load the trade study's fixtures under ``fixtures_dir`` (cycles, library, architectures,
    risk and trade-off matrices, studies, sweeps); how many rows of each kind were written.
    requirements_db.reference_data.load_reference_data loads these and the requirements."""
    report = LoadReport()
    for path in sorted((fixtures_dir / "cycles").glob("*.csv")):
        _, created, changed = load_builtin_cycle(path)
        report.add("drive cycles", created or changed)

    before = DriveUnit.objects.count()
    library_row(DriveUnit, GENERIC_DRIVE_UNIT)
    report.add("drive units", DriveUnit.objects.count() - before)

    vehicles_dir = fixtures_dir / "vehicles"
    for path in sorted(vehicles_dir.glob("*.json")):
        _, changed = load_architecture_file(path)
        report.add("architectures", changed)
    architectures = architectures_by_file(vehicles_dir)

    risk_path = fixtures_dir / "risk" / "rpn_matrix.json"
    if risk_path.exists():
        data = json.loads(risk_path.read_text(encoding="utf-8"))
        report.add("risk matrix rows", load_risk_matrix(data, architectures))
    trade_path = fixtures_dir / "risk" / "trade_off_matrix.json"
    if trade_path.exists():
        data = json.loads(trade_path.read_text(encoding="utf-8"))
        risk_matrices = {m.name: m for m in RiskMatrix.objects.filter(project=default_project())}
        report.add("trade-off rows", load_trade_off_matrix(data, architectures, risk_matrices))

    study_path = fixtures_dir / "studies" / "reference_study.json"
    if study_path.exists():
        for data in json.loads(study_path.read_text(encoding="utf-8"))["studies"]:
            load_study(data, architectures)

    for path in sorted((fixtures_dir / "sweeps").glob("*.json")):
        _, written = load_sweep_file(path)
        report.add("sweeps", written)
    return report
