"""Models of the tradestudy app, one module per concern."""

from .analysis import CalibrationJob, DriveLog, ValidationRun
from .architecture import Architecture
from .library import Battery, DriveCycle, DriveUnit, VehicleBody
from .risk import (
    RiskCase,
    RiskMatrix,
    RiskRating,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
)
from .studies import IdempotencyKey, Run, RunSeries, Study
from .sweeps import Sweep

__all__ = [
    "Architecture",
    "Battery",
    "CalibrationJob",
    "DriveCycle",
    "DriveLog",
    "DriveUnit",
    "IdempotencyKey",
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
