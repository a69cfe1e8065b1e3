"""PSC logic scenario files as evidence: where a test case's scenario lives and its fingerprint.

A test case names a scenario by its file name in the scenario folder (fixtures/scenarios/ unless
the PSC_SCENARIO_DIR setting says otherwise) without ``.json``. The file's SHA-256 is kept with
each verdict, so evidence goes stale as soon as the file is edited.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from django.conf import settings

# A bare file name: no path separators or dots, so a name can never reach outside the folder.
NAME_PATTERN = re.compile(r"^[A-Za-z0-9_-]+$")


class ScenarioNotFoundError(ValueError):
    """A scenario name that is not a file of the scenario folder."""


def scenario_dir() -> Path:
    return Path(
        getattr(settings, "PSC_SCENARIO_DIR", Path(settings.BASE_DIR) / "fixtures" / "scenarios")
    )


def scenario_path(name: str) -> Path:
    """The file of scenario ``name``; ScenarioNotFoundError names the problem."""
    if not NAME_PATTERN.match(name or ""):
        raise ScenarioNotFoundError(
            f"{name!r} is not a scenario name (letters, digits, _ and -; no .json)"
        )
    path = scenario_dir() / f"{name}.json"
    if not path.is_file():
        raise ScenarioNotFoundError(f"no scenario file {name}.json in {scenario_dir()}")
    return path


def sha256_of(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()
