"""Choice sets of the requirements_db app."""

from django.db import models

from simcore.logdata import LOG_SIGNALS
from simcore.procedures import metric_keys


class Category(models.TextChoices):
    SAFETY = "safety", "Software and systems safety"
    HARDWARE = "hardware", "Hardware"
    PERFORMANCE = "performance", "Performance"


class VerificationMethod(models.TextChoices):
    TEST = "test", "Test"
    ANALYSIS = "analysis", "Analysis"
    INSPECTION = "inspection", "Inspection"
    DEMONSTRATION = "demonstration", "Demonstration"


class VModelLevel(models.TextChoices):
    MIL = "MIL", "Model in the loop"
    SIL = "SIL", "Software in the loop"
    HIL = "HIL", "Hardware in the loop"
    VIL = "VIL", "Vehicle in the loop"


class Comparator(models.TextChoices):
    LE = "<=", "<="
    LT = "<", "<"
    GE = ">=", ">="
    GT = ">", ">"
    EQ = "==", "=="


class TestLegKind(models.TextChoices):
    __test__ = False  # not a pytest test class despite the name

    SAFETY = "systems_safety", "Systems safety"
    FUNCTIONALITY = "functionality", "Functionality"
    PERFORMANCE = "performance", "Performance"
    ENERGY = "energy_consumption", "Energy consumption"
    CAVS = "cavs", "CAVs"
    CALIBRATION = "calibration", "Calibration"


class ChangeAction(models.TextChoices):
    CREATED = "created", "Created"
    CHANGED = "changed", "Changed"
    DELETED = "deleted", "Deleted"


# The simcore result keys a measurable requirement or test case can name: the figures of
# simcore's test procedures (simcore.procedures), and a model validation's.
METRICS = metric_keys()
# A model validation's figures (simcore.validation): the minima over the logged signals, and
# per signal ``nccp.<signal>`` / ``correlation_coefficient.<signal>``.
VALIDATION_SIGNALS = tuple(LOG_SIGNALS)
VALIDATION_METRICS = (
    "nccp_min",
    "correlation_coefficient_min",
    *(f"nccp.{signal}" for signal in VALIDATION_SIGNALS),
    *(f"correlation_coefficient.{signal}" for signal in VALIDATION_SIGNALS),
)
METRICS = (*METRICS, *VALIDATION_METRICS)


class Verdict(models.TextChoices):
    PASSED = "passed", "Passed"
    FAILED = "failed", "Failed"


class VerificationStatus(models.TextChoices):
    """A requirement's status, rolled up from the evidence of its test cases."""

    VERIFIED = "verified", "Verified"
    FAILED = "failed", "Failed"
    NOT_VERIFIED = "not_verified", "Not verified"
    STALE = "stale", "Stale"
