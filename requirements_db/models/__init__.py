"""Models of the requirements_db app."""

from .history import ChangeRecord
from .requirements import Requirement, TestCase, TestLeg
from .verification import TestLog, Verification

__all__ = ["ChangeRecord", "Requirement", "TestCase", "TestLeg", "TestLog", "Verification"]
