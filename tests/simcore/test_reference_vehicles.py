"""The model against published figures (docs/model.md section 7) and their tolerances.

Stock LYRIQ: IVM-60 within 10 % of the vehicle test (5.9 s); UDDS and HWFET unadjusted MPGe within
7 % of EPA (136, 118.1). Mach-E (EPA coast-down road load): MPGe within 7 % of 146.3 / 127.3 and
0-60 within 10 % of 6.1 s.
"""

import pytest

from simcore import run_test

from .conftest import reference_spec


@pytest.fixture(scope="module")
def lyriq():
    spec = reference_spec("lyriq_stock_rwd")
    return {t: run_test(spec, t) for t in ("ivm60", "udds", "hwfet", "braking", "50-70")}


@pytest.fixture(scope="module")
def mach_e():
    spec = reference_spec("mach_e_rwd_er")
    return {t: run_test(spec, t) for t in ("ivm60", "udds", "hwfet")}


def test_it_matches_the_lyriq_ivm60_vehicle_test(lyriq):
    assert lyriq["ivm60"]["ivm60_s"] == pytest.approx(5.9, rel=0.10)


def test_it_matches_the_lyriq_epa_mpge(lyriq):
    assert lyriq["udds"]["mpge"] == pytest.approx(136.0, rel=0.07)
    assert lyriq["hwfet"]["mpge"] == pytest.approx(118.1, rel=0.07)


def test_it_is_closer_to_epa_than_the_source_model(lyriq):
    # the source model was -9.7 % (UDDS) and -7.2 % (HWFET) off EPA
    assert abs(lyriq["udds"]["mpge"] / 136.0 - 1) < 0.097
    assert abs(lyriq["hwfet"]["mpge"] / 118.1 - 1) < 0.072


def test_it_stops_the_lyriq_within_adhesion(lyriq):
    # adhesion-limited: never shorter than v^2 / (2 mu g) with mu = 1.0, and near the 44 m test
    assert lyriq["braking"]["braking_distance_m"] >= 26.8224**2 / (2 * 1.0 * 9.80665)
    assert lyriq["braking"]["braking_distance_m"] == pytest.approx(44.0, rel=0.15)


def test_it_matches_the_mach_e_epa_mpge(mach_e):
    assert mach_e["udds"]["mpge"] == pytest.approx(146.3, rel=0.07)
    assert mach_e["hwfet"]["mpge"] == pytest.approx(127.3, rel=0.07)


def test_it_matches_the_mach_e_0_60(mach_e):
    assert mach_e["ivm60"]["ivm60_s"] == pytest.approx(6.1, rel=0.10)


def test_it_orders_the_candidates_by_power():
    # arch 3 (2 x 210 kW) is quicker than arch 1 (50 + 182 kW), which is quicker than arch 2
    t = {
        n: run_test(reference_spec(n), "ivm60")["ivm60_s"]
        for n in ("arch1_efad_idm190_awd", "arch2_aam_rwd", "arch3_dual_idm190_awd")
    }
    assert t["arch3_dual_idm190_awd"] < t["arch1_efad_idm190_awd"] < t["arch2_aam_rwd"]
