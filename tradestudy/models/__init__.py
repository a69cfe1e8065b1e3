"""The models of the tradestudy app: each feature's ``models`` module, gathered here, where
Django (and every ``from tradestudy.models import ...``) finds them."""

from tradestudy.architectures.models import Architecture
from tradestudy.calibration.models import CalibrationJob
from tradestudy.jobs.models import IdempotencyKey, Job, Run, RunSeries
from tradestudy.library.models import Battery, DriveCycle, DriveUnit, VehicleBody
from tradestudy.risk.models import (
    RiskCase,
    RiskMatrix,
    RiskRating,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
)
from tradestudy.studies.models import Study
from tradestudy.sweeps.models import Sweep
from tradestudy.validation.models import DriveLog, ValidationRun

__all__ = [
    "Architecture",
    "Battery",
    "CalibrationJob",
    "DriveCycle",
    "DriveLog",
    "DriveUnit",
    "IdempotencyKey",
    "Job",
    "RiskCase",
    "RiskMatrix",
    "RiskRating",
    "Run",
    "RunSeries",
    "Study",
    "Sweep",
    "TradeOffCriterion",
    "TradeOffMatrix",
    "TradeOffScore",
    "ValidationRun",
    "VehicleBody",
]
