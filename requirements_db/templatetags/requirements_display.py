"""Template filters of the requirements pages (``{% load requirements_display %}``): statuses
and verdicts by their labels, criteria and measured values as their figures write them, a
scenario's expectations as rows (requirements_db.display)."""

from django import template

from requirements_db import display
from tradestudy import choices

register = template.Library()


@register.filter
def status_label(value):
    """``"not_verified"|status_label`` -> Not verified."""
    return display.status_label(value)


@register.filter
def verdict_label(value):
    return display.verdict_label(value)


@register.filter
def criterion(item):
    """A test case's or a piece of evidence's criterion: ``IVM to 60 mph ≤ 6.50 s``."""
    return display.criterion_of(item)


@register.simple_tag
def requirement_criterion(requirement, cases=()):
    """A requirement's criterion, its figure as its test cases (or their evidence) measure it."""
    return display.criterion_of(requirement, cases)


@register.filter
def measured(verification):
    """The value a piece of evidence measured, with its figure's decimals and unit."""
    return display.measured(verification)


@register.filter
def test_label(test):
    return display.test_label(test)


@register.filter
def run_test_label(run):
    return display.run_test_label(run)


@register.filter
def expectations(results):
    return display.expectations(results)


@register.filter
def strategy_label(name):
    """``"PO"|strategy_label`` -> PO: Penalised optimal."""
    return choices.strategy_label(name)
