"""Logged drives for the validation and calibration tests, made by the model itself (with
noise when asked), so the truth behind them is known."""

from __future__ import annotations

import numpy as np

from simcore.cycles import Cycle, builtin_cycle
from simcore.logdata import log_to_csv
from simcore.validation import synthesise_log

SIGNALS = ("battery_current_a", "battery_voltage_v", "soc")


def short_cycle(name: str = "udds", seconds: float = 300.0) -> Cycle:
    """The first ``seconds`` of a shipped cycle (enough dynamics, a fraction of the time)."""
    cycle = builtin_cycle(name)
    keep = cycle.time_s <= seconds
    return Cycle(
        f"{name}_{seconds:g}s", cycle.time_s[keep], cycle.speed_mps[keep], cycle.grade[keep]
    )


def log_csv(
    document: dict,
    signals: tuple[str, ...] = SIGNALS,
    noise: dict[str, float] | None = None,
    seed: int = 1,
    cycle: Cycle | None = None,
) -> str:
    """CSV text of a drive logged on ``document`` (see simcore.logdata for the columns)."""
    log = synthesise_log(document, cycle or short_cycle(), signals, noise=noise, seed=seed)
    return log_to_csv(log)


def scaled_noise_free(csv_text: str, column: str, factor: float) -> str:
    """The same CSV with one column multiplied by ``factor`` (a model that is off)."""
    lines = csv_text.strip().split("\n")
    at = lines[0].split(",").index(column)
    out = [lines[0]]
    for line in lines[1:]:
        cells = line.split(",")
        cells[at] = repr(float(np.float64(cells[at]) * factor))
        out.append(",".join(cells))
    return "\n".join(out) + "\n"
