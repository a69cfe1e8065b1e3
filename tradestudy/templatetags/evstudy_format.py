"""Template filters of the pages: figures with a fixed number of decimals, "-" for none."""

from django import template

register = template.Library()


@register.filter
def figure(value, decimals=None):
    """``12.345|figure:1`` -> 12.3; None, NaN and non-numbers show as "-"."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != value:
        return "-"
    if decimals is None:
        return f"{value:g}"
    return f"{value:.{int(decimals)}f}"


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
