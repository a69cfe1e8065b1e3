"""The formatting layer: how a number, a figure, a spec path, a strategy and a choice are
written, whatever page, export or report writes them."""

import pytest
from django.template import Context, Template

from simcore import procedures
from tradestudy import formatting as f
from tradestudy.choices import (
    RunStatus,
    strategy_description,
    strategy_label,
    strategy_legend,
)
from tradestudy.risk.display import is_money


@pytest.mark.parametrize(
    ("value", "decimals", "text"),
    [
        (2300.0, None, "2,300"),
        (1234567.0, None, "1,234,567"),
        (12.3456, None, "12.35"),
        (0.012345, None, "0.01235"),
        (12.345, 1, "12.3"),
        (18000.0, 0, "18,000"),
        (3.15544e-28, None, "3.155 × 10⁻²⁸"),
        (6.02e23, None, "6.02 × 10²³"),
        (None, 2, "—"),
        (float("nan"), None, "—"),
        (float("inf"), None, "—"),
        (True, None, "—"),
        ("12", None, "—"),
    ],
)
def test_it_writes_a_number_grouped_with_four_significant_digits_or_fixed_decimals(
    value, decimals, text
):
    assert f.number(value, decimals) == text


def test_it_never_writes_a_negative_zero():
    assert f.number(-0.0004, 3) == "0.000"
    assert f.number(-0.0, None) == "0"
    assert f.number(-0.04, 1) == "0.0"
    assert f.number(-0.06, 1) == "-0.1"
    assert f.signed(-0.0004, 2) == "0.00"
    assert f.signed(1.0, 2) == "+1.00"
    assert f.signed(-4.2, 0) == "-4"


def test_it_writes_a_given_value_with_every_digit_and_a_form_value_that_parses_back():
    assert f.exact(101325.0) == "101,325"
    assert f.exact(2681.0, grouping=False) == "2681"
    assert f.exact(0.1 + 0.2) == "0.3"
    assert f.exact(3.9e-07) == "3.9 × 10⁻⁷"
    assert f.number(101325.5, grouping=False) == "101326"
    for value in (230.0, 0.1 + 0.2, 3.9e-07, 1e20):
        assert float(f.input_number(value)) == value
    assert f.input_number(230.0) == "230"


def test_it_writes_a_quantity_with_its_unit():
    assert f.quantity(1234.56, "kWh/100 mi", 1) == "1,234.6 kWh/100 mi"
    assert f.quantity(None, "s", 2) == "—"
    assert f.quantity(3.0, "", 0) == "3"


def test_it_finds_a_figure_in_its_procedure_or_among_the_run_figures():
    ivm = f.figure_definition("ivm60", "ivm60_s")
    assert (ivm.label, ivm.unit, ivm.decimals) == ("IVM to 60 mph", "s", 2)
    hwfet = f.figure_definition("hwfet", "energy_kwh_per_100mi")
    assert hwfet is procedures.PROCEDURES["hwfet"].figure("energy_kwh_per_100mi")
    assert f.figure_definition("udds", "wall_time_s") is f.RUN_FIGURES["wall_time_s"]
    # a library cycle's run reports what the energy tests do
    assert f.figure_definition("cycle", "mpge").decimals == 0
    # ... without an energy test's name in their labels
    assert f.figure_heading("cycle", "energy_kwh_per_100mi") == "Energy (kWh/100 mi)"
    assert f.figure_definition("cycle", "range_mi").label == "range"
    assert f.figure_definition("cycle", "mpge").label == "fuel economy"
    plain = f.figure_definition("udds", "no_such_key")
    assert (plain.label, plain.unit) == ("no such key", "")
    assert f.figure_text("udds", "energy_kwh_per_100mi", 22.849) == "22.8 kWh/100 mi"
    assert f.figure_heading("50-70", "max_speed_error_mph") == "Largest speed error (mph)"
    assert f.figure_heading("ivm60", "ivm60_s") == "IVM to 60 mph (s)"


def test_it_names_a_choice_a_test_and_a_strategy_by_its_label():
    assert f.choice_label(RunStatus, "succeeded") == "Succeeded"
    assert f.choice_label([("a", "Alpha")], "b") == "b"
    assert f.choice_label(RunStatus, None) == ""
    assert f.test_label("ivm60") == "IVM to 60 mph"
    assert f.test_label("all") == "All tests"
    assert strategy_label("po") == "PO: Penalised optimal"
    assert strategy_label("XX") == "XX"
    assert "fixed share" in strategy_description("FR")
    assert [s["name"] for s in strategy_legend(["UO", "fr", "", "FR"])] == ["FR", "UO"]


@pytest.mark.parametrize(
    ("path", "label"),
    [
        ("body.mass_kg", "Body mass (kg)"),
        ("battery.auxiliary_load_w", "Battery auxiliary load (W)"),
        ("drive_units[rear].gear_ratio", "Rear unit gear ratio"),
        ("drive_units[front].loss_model.kc", "Front unit loss model Kc"),
        ("drive_units[0].peak_torque_nm", "Drive unit 1 peak torque (N·m)"),
        ("body.road_load.epa_B_lbf_per_mph", "Body road load EPA B (lbf/mph)"),
        ("controller.fr_rear_share", "Controller FR rear torque share"),
        ("not a path", "not a path"),
    ],
)
def test_it_writes_a_spec_path_in_words_with_its_unit(path, label):
    assert f.spec_path_label(path) == label


def test_it_labels_a_spec_key_and_writes_its_value():
    assert f.spec_label("ambient_temperature_k") == "Ambient temperature (K)"
    assert f.spec_label("wheel_inertia_kg_m2") == "Wheel inertia (kg·m²)"
    assert f.spec_label("ocv_table") == "OCV table"
    assert f.spec_key_parts("peak_power_kw") == ("Peak power", "kW")
    assert f.spec_value(True) == "yes"
    assert f.spec_value(101325) == "101,325"
    assert f.spec_value(None) == "—"


def test_it_says_how_a_fit_ended_in_words():
    assert f.fit_ending("`gtol` termination condition is satisfied.", True) == (
        "converged: the gradient fell below its tolerance"
    )
    both = f.fit_ending("Both `ftol` and `xtol` termination conditions are satisfied.", True)
    assert both.startswith("converged: the cost and the parameters")
    budget = f.fit_ending("The maximum number of function evaluations is exceeded.", False)
    assert budget.startswith("stopped at the simulation budget")
    assert f.fit_ending("something new", False) == "did not converge: something new"


def test_it_tells_money_apart():
    assert is_money("USD") and is_money("kEUR") and is_money("$")
    assert not is_money("weeks") and not is_money("kWh") and not is_money("1-10")


def test_the_template_filters_write_through_the_layer():
    template = Template(
        "{% load evstudy_format %}{{ a|figure:3 }} {{ b|num }} {{ c|spec_path }} "
        "{{ d|strategy }} {{ e|strategy }} {{ s|status_label }}"
    )
    text = template.render(
        Context({"a": -0.0001, "b": 2300.0, "c": "body.mass_kg", "d": "TA", "e": "", "s": "queued"})
    )
    assert text.startswith('0.000 2,300 Body mass (kg) <abbr class="strategy" title="TA: ')
    assert text.endswith(">TA</abbr> the spec&#x27;s own Queued")
