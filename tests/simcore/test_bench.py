"""``python -m simcore bench`` prints a table and then one JSON line of the the README shape
(checked on its quick form: one repeat, one vehicle in the study)."""

import json

from simcore.cli import main
from simcore.spec import STRATEGIES

KEYS = {
    "udds_ms",
    "hwfet_ms",
    "uo_table_build_s",
    "reference_study_s",
    "fastsim_bolt_udds_ms",
    "fr_udds_over_fastsim",
}


def test_bench_json_line_shape(capsys):
    assert main(["bench", "--quick"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) > 1  # the table comes first
    out = json.loads(lines[-1])
    assert set(out) == KEYS
    for cycle in ("udds_ms", "hwfet_ms"):
        assert list(out[cycle]) == list(STRATEGIES)
        assert all(isinstance(v, float) and v > 0 for v in out[cycle].values())
    assert out["uo_table_build_s"] > 0 and out["reference_study_s"] > 0
    if out["fastsim_bolt_udds_ms"] is None:
        assert out["fr_udds_over_fastsim"] is None


def test_bench_rejects_bad_repeats(capsys):
    assert main(["bench", "--repeats", "0"]) == 2
    assert "repeats" in capsys.readouterr().err
