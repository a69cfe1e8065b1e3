"""The command line contract of the README, run as a real subprocess."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import VEHICLES_DIR

ARCH1 = str(VEHICLES_DIR / "arch1_efad_idm190_awd.json")
REPO = Path(__file__).resolve().parents[2]


def _run(*args):
    return subprocess.run(
        [sys.executable, "-m", "simcore", *args], capture_output=True, text=True, cwd=REPO
    )


def test_it_prints_one_json_object_for_a_test():
    proc = _run("run", ARCH1, "--test", "udds", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["test"] == "udds" and out["strategy"] == "FR" and out["regen"] is True
    for key in (
        "energy_kwh_per_100mi",
        "mpge",
        "distance_mi",
        "range_mi",
        "max_speed_error_mph",
        "rms_speed_error_mph",
        "wall_time_s",
    ):
        assert isinstance(out[key], float)


def test_it_runs_all_tests_keyed_by_name():
    proc = _run("run", ARCH1, "--test", "all", "--json", "--strategy", "ta", "--no-regen")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert set(out) == {
        "ivm60", "0-100", "50-70", "braking", "udds", "hwfet", "us06", "wltc3b", "range"
    }  # fmt: skip
    assert out["ivm60"]["ivm60_s"] > 0
    assert out["50-70"]["t50_70_s"] > 0
    assert out["braking"]["braking_distance_m"] > 0
    assert all(v["strategy"] == "TA" and v["regen"] is False for v in out.values())
    r = out["range"]
    combined = 0.55 * r["udds"]["range_mi"] + 0.45 * r["hwfet"]["range_mi"]
    assert r["range_combined_mi"] == pytest.approx(combined)
    assert r["range_adjusted_mi"] == pytest.approx(0.7 * combined)


def test_it_runs_a_cycle_file(tmp_path):
    csv = tmp_path / "short.csv"
    csv.write_text("time_s,speed_kph\n" + "".join(f"{t},{min(t, 30) * 2}\n" for t in range(60)))
    proc = _run("run", ARCH1, "--test", "udds", "--cycle-file", str(csv), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["distance_mi"] == pytest.approx(
        (0.5 * 30 * 60 / 3.6 + 29 * 60 / 3.6) / 1609.344, rel=0.01
    )


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (("run", "missing.json", "--test", "udds"), "missing.json: no such file"),
        (("run", "{bad}", "--test", "udds"), "bad JSON"),
        (("run", "{unknown}", "--test", "udds"), "body.colour: unknown key"),
        (("run", "{negative}", "--test", "udds"), "body.mass_kg: must be > 0"),
        (("run", ARCH1, "--test", "udds", "--strategy", "XYZ"), "--strategy: unknown strategy"),
        (("run", ARCH1, "--test", "sprint"), "--test: unknown test 'sprint'"),
        (("run", ARCH1), "--test"),
        (("run", ARCH1, "--test", "udds", "--cycle-file", "{badcsv}"), "line 3"),
        (("run", ARCH1, "--test", "ivm60", "--cycle-file", "{badcsv}"), "--cycle-file"),
        (("fly",), "invalid choice"),
    ],
)
def test_it_rejects_bad_input_with_one_line_and_exit_2(tmp_path, args, words):
    doc = json.loads(Path(ARCH1).read_text())
    files = {
        "{bad}": "{ not json",
        "{unknown}": json.dumps({**doc, "body": {**doc["body"], "colour": "red"}}),
        "{negative}": json.dumps({**doc, "body": {**doc["body"], "mass_kg": -1}}),
        "{badcsv}": "time_s,speed_mps\n0,0\n0,1\n",
    }
    real = []
    for a in args:
        if a in files:
            path = tmp_path / ("f.csv" if a == "{badcsv}" else "f.json")
            path.write_text(files[a])
            a = str(path)
        real.append(a)
    proc = _run(*real)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert words in lines[0]
    assert "Traceback" not in proc.stderr
