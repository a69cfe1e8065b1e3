"""``python -m simcore scenario FILE --json``, run as a real subprocess."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "fixtures" / "scenarios"


def _run(*args):
    return subprocess.run(
        [sys.executable, "-m", "simcore", "scenario", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
    )


def test_it_prints_one_json_object():
    proc = _run(str(SCENARIOS / "pm_power_up_nominal.json"), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["scenario"] == "pm_power_up_nominal" and out["passed"] is True
    assert "PSC-PM-001" in out["requirements"]
    assert all(e["passed"] and "observed_s" in e for e in out["expectations"])
    assert out["trace_summary"]["final"]["power_mode"] == "PROPULSION_ACTIVE"
    assert isinstance(out["wall_time_s"], float)


def test_a_failed_expectation_exits_1(tmp_path):
    doc = json.loads((SCENARIOS / "pm_power_up_nominal.json").read_text())
    doc["expect"] = [{"signal": "power_mode", "value": "PROPULSION_ACTIVE", "within_s": [0, 0.1]}]
    path = tmp_path / "too_fast.json"
    path.write_text(json.dumps(doc))
    proc = _run(str(path), "--json")
    assert proc.returncode == 1
    assert json.loads(proc.stdout)["passed"] is False
    table = _run(str(path))
    assert table.returncode == 1 and "FAIL" in table.stdout


@pytest.mark.parametrize(
    ("content", "needle"),
    [
        (None, "no such file"),
        ('{"schema": "psc-scenario/1",\n  "name": }', "line 2 column"),
        (
            '{"schema": "psc-scenario/1", "name": "x", "requirements": ["R"], "duration_s": 1, '
            '"inputs": [], "expect": [{"signal": "colour", "value": 1}]}',
            "expect[0].signal",
        ),
    ],
)
def test_bad_input_exits_2_with_one_line_on_stderr(tmp_path, content, needle):
    path = tmp_path / "scenario.json"
    if content is not None:
        path.write_text(content)
    proc = _run(str(path), "--json")
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in proc.stderr


def test_a_missing_argument_is_bad_input():
    proc = _run()
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
