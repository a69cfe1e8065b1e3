"""Energy ordering of the strategies on architecture 1 (UDDS, HWFET, regen on and off) and the
docs/model.md section 7 reference figures.

UO is the pointwise minimum of loss on the trajectory every strategy follows, so its energy is at
or below every other strategy's; GO minimises the *penalised* cost, so its energy equals UO's to
rounding (at or above it when lambda > 0) while its penalised cost is the lowest.
"""

import pytest

from .strategy_runs import energy_kwh_per_100mi

SECTION_7_UDDS_REGEN_OFF = {"TA": 38.3, "FR": 38.7, "UO": 37.5, "PO": 37.7}
ROUNDING = 1e-9


@pytest.mark.parametrize("cycle", ["udds", "hwfet"])
@pytest.mark.parametrize("regen", [True, False])
def test_uo_is_least_energy(cycle, regen):
    e = {s: energy_kwh_per_100mi(s, cycle, regen) for s in ("FR", "TA", "UO", "PO", "POTA", "GO")}
    for other in ("FR", "TA", "PO", "POTA"):
        assert e["UO"] <= e[other] * (1 + ROUNDING), other
    # GO <= UO <= PO on energy, to the rounding by which GO's penalised optimum exceeds UO
    assert e["GO"] <= e["UO"] * (1 + 1e-6)
    assert e["UO"] <= e["PO"] * (1 + ROUNDING)


@pytest.mark.parametrize("strategy", list(SECTION_7_UDDS_REGEN_OFF))
def test_section_7_udds_regen_off(strategy):
    got = energy_kwh_per_100mi(strategy, "udds", False)
    assert got == pytest.approx(SECTION_7_UDDS_REGEN_OFF[strategy], rel=0.05)
