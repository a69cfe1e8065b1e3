"""Template filters and tags of the pages: every number, figure, spec path, test, strategy and
status a template writes goes through tradestudy.formatting."""

from django import template
from django.utils.html import format_html

from tradestudy import formatting
from tradestudy.choices import RunStatus, strategy_description, strategy_label

register = template.Library()


def _decimals(decimals):
    return None if decimals in (None, "") else int(decimals)


@register.filter
def figure(value, decimals=None):
    """``12.345|figure:1`` -> 12.3; an em dash for none (as ``num``, its older name)."""
    return formatting.number(value, _decimals(decimals))


@register.filter
def has_chart(charts, chart_id):
    return any(chart.get("id") == chart_id for chart in charts or [])


METRES_PER_MILE = 1609.344


@register.filter
def miles(metres):
    """A distance in metres as miles (for ``|figure``); a non-number stays as it is."""
    if isinstance(metres, bool) or not isinstance(metres, (int, float)):
        return metres
    return metres / METRES_PER_MILE


@register.filter
def num(value, decimals=None):
    """``2300.0|num`` -> 2,300; ``12.345|num:1`` -> 12.3; an em dash for none."""
    return formatting.number(value, _decimals(decimals))


@register.filter
def exact(value):
    """A value as it was given, every digit: ``101325.0|exact`` -> 101,325."""
    return formatting.exact(value)


@register.filter
def signed(value, decimals=None):
    """A difference with its sign: ``1.2|signed:1`` -> +1.2; never -0.0."""
    return formatting.signed(value, _decimals(decimals))


@register.filter
def spec_path(path):
    """``body.mass_kg`` -> Body mass (kg)."""
    return formatting.spec_path_label(str(path))


@register.filter
def test_label(test):
    """``ivm60`` -> IVM to 60 mph."""
    return formatting.test_label(test)


@register.filter
def status_label(status):
    """A job's status by its label: ``succeeded`` -> Succeeded."""
    return formatting.choice_label(RunStatus, status)


@register.filter
def strategy(name, own="the spec's own"):
    """A strategy code with its description as a tooltip (``<abbr title>``); ``own`` (the
    argument) when none is set."""
    if not name:
        return own
    description = strategy_description(name)
    if not description:
        return name
    label = strategy_label(name)
    return format_html('<abbr class="strategy" title="{}: {}">{}</abbr>', label, description, name)


@register.filter
def strategy_name(name, own="the spec's own"):
    """``PO`` -> PO: Penalised optimal; ``own`` (the argument) when none is set."""
    return strategy_label(name) if name else own


@register.simple_tag
def quantity(value, unit="", decimals=None):
    """``{% quantity 1234.5 "kWh" 1 %}`` -> 1,234.5 kWh."""
    return formatting.quantity(value, unit, _decimals(decimals))


@register.simple_tag
def figure_text(test, key, value):
    """``{% figure_text "udds" "energy_kwh_per_100mi" value %}`` -> 22.8 kWh/100 mi."""
    return formatting.figure_text(test, key, value)


@register.simple_tag
def figure_number(test, key, value):
    """``{% figure_number "udds" "energy_kwh_per_100mi" value %}`` -> 22.8 (no unit)."""
    return formatting.number(value, formatting.figure_definition(test, key).decimals)


@register.simple_tag
def figure_heading(test, key):
    """``{% figure_heading "udds" "energy_kwh_per_100mi" %}`` -> UDDS energy (kWh/100 mi)."""
    return formatting.figure_heading(test, key)
