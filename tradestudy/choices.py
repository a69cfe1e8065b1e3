"""Choice sets of the tradestudy app, in one place so models, admin and API agree."""

from django.db import models

from simcore.spec import STRATEGIES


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


class SimTest(models.TextChoices):
    """The tests of the simcore command line (README, "Command line")."""

    IVM60 = "ivm60", "IVM to 60 mph"
    T50_70 = "50-70", "50-70 mph"
    BRAKING = "braking", "60-0 mph braking"
    UDDS = "udds", "UDDS"
    HWFET = "hwfet", "HWFET"
    US06 = "us06", "US06"
    WLTC3B = "wltc3b", "WLTC class 3b"
    RANGE = "range", "Range (UDDS + HWFET)"
    ALL = "all", "All tests"


# A run may also simulate a drive cycle of the library (built-in or uploaded): simcore's test
# "cycle", given the trace. Studies and sweeps take the shipped tests only.
CYCLE_TEST = "cycle"
RUN_TEST_CHOICES = [*SimTest.choices, (CYCLE_TEST, "A library drive cycle")]

# The strategy names are simcore's; labels are the names themselves.
STRATEGY_CHOICES = [(name, name) for name in STRATEGIES]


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
