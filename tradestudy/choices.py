"""Choice sets of the tradestudy app, in one place so models, admin and API agree."""

from django.core.exceptions import ValidationError
from django.db import models

from simcore.procedures import ALL, CYCLE, PROCEDURES
from simcore.strategies import STRATEGIES


class Axle(models.TextChoices):
    FRONT = "front", "Front"
    REAR = "rear", "Rear"


class DriveUnitOrder(models.TextChoices):
    # The spec lists drive units in a list; its order is kept so a document round-trips.
    FRONT_FIRST = "front_first", "Front unit listed first"
    REAR_FIRST = "rear_first", "Rear unit listed first"


class CycleSource(models.TextChoices):
    BUILTIN = "builtin", "Built-in (shipped)"
    UPLOAD = "upload", "Uploaded"


# The tests and strategies are simcore's registries (simcore.procedures, simcore.strategies):
# a new one needs no change here and no migration, as the columns validate names against them.
TEST_CHOICES = [*PROCEDURES.choices(), (ALL, "All tests")]
# A run may also simulate a drive cycle of the library (built-in or uploaded): simcore's test
# "cycle", given the trace. Studies and sweeps take the shipped tests only.
CYCLE_TEST = CYCLE
RUN_TEST_CHOICES = [*TEST_CHOICES, (CYCLE_TEST, "A library drive cycle")]
STRATEGY_CHOICES = STRATEGIES.choices()
# a form's options: "PO: Penalised optimal"
STRATEGY_FORM_CHOICES = [(name, f"{name}: {label}") for name, label in STRATEGY_CHOICES]


def test_names() -> tuple[str, ...]:
    """The tests a study or sweep may name: every shipped test, and ``all``."""
    return (*PROCEDURES.names(), ALL)


def strategy_label(name: str) -> str:
    """``PO: Penalised optimal`` for a strategy name; the name itself when it is unknown."""
    entry = STRATEGIES.get((name or "").upper())
    return f"{entry.name}: {entry.label}" if entry else name


def strategy_description(name: str) -> str:
    """What a strategy does, in a sentence (its registry entry's ``description``); "" when
    the name is unknown."""
    entry = STRATEGIES.get((name or "").upper())
    return entry.description if entry else ""


def strategy_legend(names) -> list[dict[str, str]]:
    """The strategies among ``names`` (in the registry's order), each with its code, label
    and description: the legend of a page that shows their codes."""
    wanted = {(name or "").upper() for name in names}
    return [
        {"name": s.name, "label": s.label, "description": s.description}
        for s in STRATEGIES.entries()
        if s.name in wanted
    ]


def validate_run_test(value: str) -> None:
    """A run's test: a shipped test, ``all`` or ``cycle``."""
    if value not in (*test_names(), CYCLE_TEST):
        raise ValidationError(PROCEDURES.unknown(value))


def validate_strategy(value: str) -> None:
    """A strategy name of simcore's registry (blank means the spec's own)."""
    if value and value not in STRATEGIES:
        raise ValidationError(STRATEGIES.unknown(value))


class RunStatus(models.TextChoices):
    QUEUED = "queued", "Queued"
    RUNNING = "running", "Running"
    SUCCEEDED = "succeeded", "Succeeded"
    FAILED = "failed", "Failed"


class RiskCategory(models.TextChoices):
    INTEGRATION = "integration", "Integration effort"
    SUPPLIER = "supplier", "Supplier support"
    LEAD_TIME = "lead_time", "Lead time"
    COST = "cost", "Cost"
    PACKAGING = "packaging", "Packaging"
    THERMAL = "thermal", "Thermal"
    SOFTWARE = "software", "Software complexity"
    SAFETY = "safety", "Functional safety"
    PERFORMANCE = "performance", "Performance"
    OTHER = "other", "Other"


class CriterionKind(models.TextChoices):
    MANUAL = "manual", "Rated by the team"
    SIMULATED = "simulated", "Simulated figure"
    RISK = "risk", "Total RPN of the risk matrix"


class Direction(models.TextChoices):
    HIGHER_IS_BETTER = "higher", "Higher is better"
    LOWER_IS_BETTER = "lower", "Lower is better"


class Normalisation(models.TextChoices):
    MIN_MAX = "min_max", "Min-max (best 1, worst 0)"
    BEST_RATIO = "best_ratio", "Ratio to the best (best 1)"
