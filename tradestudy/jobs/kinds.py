"""The registry of job kinds: what the claim protocol needs to know of each.

A kind names its model (a :class:`tradestudy.jobs.models.Job`: status, progress, claim token,
attempts), what executes a claim of it, the model fields of the rows its status feeds (a run's
study and sweep) and what refreshes them. The modules that define a kind register it
(:mod:`tradestudy.jobs.runs`, :mod:`tradestudy.validation.services`,
:mod:`tradestudy.calibration.services`); the app's ``ready`` imports them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class JobKind:
    name: str
    model: type
    execute: Callable[[Any], bool]  # a Claim -> False if the claim was lost meanwhile
    parent_fields: tuple[str, ...] = ()
    on_finished: Callable[[dict], None] = lambda row: None  # a row with the parent fields


KINDS: dict[str, JobKind] = {}


def register(kind: JobKind) -> JobKind:
    if kind.name in KINDS:
        raise ValueError(f"job kind {kind.name!r} is registered twice")
    KINDS[kind.name] = kind
    return kind


def kind_of(model: type) -> JobKind:
    """The kind whose model is ``model``."""
    for kind in KINDS.values():
        if kind.model is model:
            return kind
    raise LookupError(f"no job kind is registered for {model.__name__}")
