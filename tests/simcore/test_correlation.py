"""NCCP and the correlation coefficient (docs/model.md section 6)."""

import numpy as np
import pytest

from simcore import SimcoreInputError, correlation_coefficient, nccp

T = np.linspace(0, 20, 2001)
X = np.sin(T) + 0.3 * np.sin(3.1 * T) + 1.0


def test_it_gives_one_for_identical_signals():
    assert nccp(X, X) == pytest.approx(1.0, abs=1e-12)
    assert correlation_coefficient(X, X) == pytest.approx(1.0, abs=1e-12)


def test_it_penalises_amplitude_but_not_a_small_shift():
    assert nccp(X, 0.5 * X) == pytest.approx(0.5, abs=1e-12)
    shifted = np.roll(X, 5)
    assert nccp(X, shifted) > 0.99
    assert correlation_coefficient(X, 0.5 * X) == pytest.approx(1.0)
    assert correlation_coefficient(X, -X) == pytest.approx(-1.0)


def test_it_matches_the_direct_definition():
    rng = np.random.default_rng(1)
    x, y = rng.normal(size=300), rng.normal(size=300)
    direct = np.max(np.correlate(x, y, mode="full")) / max(np.dot(x, x), np.dot(y, y))
    assert nccp(x, y) == pytest.approx(direct, rel=1e-9)


def test_it_refuses_mismatched_signals():
    with pytest.raises(SimcoreInputError):
        nccp(X, X[:-1])
