"""Shared fixtures of the job tests: an architecture and runs in known claim states."""

import copy
import json
from pathlib import Path

import pytest

from tradestudy.services import architecture_from_spec

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "vehicles"
# A pid no process has (pid_max is at most 2**22 on Linux).
DEAD_PID = 2**22 + 1


def vehicle_document(name: str = "arch1_efad_idm190_awd") -> dict:
    return copy.deepcopy(json.loads((FIXTURES / f"{name}.json").read_text()))


@pytest.fixture
def architecture(db):
    document = vehicle_document()
    document["controller"] = {"strategy": "FR", "regen": True}
    return architecture_from_spec(document)
