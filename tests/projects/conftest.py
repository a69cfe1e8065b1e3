"""Fixtures of the project tests."""

from tests.api.conftest import no_dispatch  # noqa: F401  (a fixture the tests share)
