"""Models of the tradestudy app, one module per concern."""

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

__all__ = [
    "Architecture",
    "Battery",
    "DriveCycle",
    "DriveUnit",
    "IdempotencyKey",
    "RiskCase",
    "RiskMatrix",
    "RiskRating",
    "Run",
    "RunSeries",
    "Study",
    "TradeOffCriterion",
    "TradeOffMatrix",
    "TradeOffScore",
    "VehicleBody",
]
