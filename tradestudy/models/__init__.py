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
from .studies import Run, Study

__all__ = [
    "Architecture",
    "Battery",
    "DriveCycle",
    "DriveUnit",
    "RiskCase",
    "RiskMatrix",
    "RiskRating",
    "Run",
    "Study",
    "TradeOffCriterion",
    "TradeOffMatrix",
    "TradeOffScore",
    "VehicleBody",
]
