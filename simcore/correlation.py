"""Model correlation against logged data (docs/model.md section 6).

NCCP = max(R_xy) / max(R_xx, R_yy): the peak of the cross-correlation of logged ``x`` and
simulated ``y`` over all lags, normalised by the larger of the two auto-correlation peaks (which
sit at zero lag). 1 means identical signals; a pure time shift keeps it near 1, a wrong amplitude
lowers it. The correlation coefficient is Pearson's r at zero lag.
"""

from __future__ import annotations

import numpy as np

from .errors import SimcoreInputError


def _pair(logged, simulated) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(logged, float)
    y = np.asarray(simulated, float)
    if x.shape != y.shape or x.ndim != 1 or x.size < 2:
        raise SimcoreInputError("logged and simulated signals must be 1-D, of equal length >= 2")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise SimcoreInputError("signals must be finite")
    return x, y


def nccp(logged, simulated) -> float:
    """Normalised cross-correlation power of two equally sampled signals."""
    x, y = _pair(logged, simulated)
    peak = max(float(np.dot(x, x)), float(np.dot(y, y)))
    if peak == 0.0:
        return 1.0
    n = x.size
    size = 1 << int(np.ceil(np.log2(2 * n - 1)))
    r_xy = np.fft.irfft(np.fft.rfft(x, size) * np.conj(np.fft.rfft(y, size)), size)
    return float(np.max(r_xy) / peak)


def correlation_coefficient(logged, simulated) -> float:
    """Pearson's correlation coefficient; nan when either signal is constant."""
    x, y = _pair(logged, simulated)
    sx, sy = np.std(x), np.std(y)
    if sx == 0.0 or sy == 0.0:
        return float("nan")
    return float(np.mean((x - x.mean()) * (y - y.mean())) / (sx * sy))
