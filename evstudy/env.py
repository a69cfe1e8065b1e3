"""Read settings from environment variables.

Each helper returns a typed value or raises ImproperlyConfigured naming the variable and the
value it could not use, so a misconfigured deployment fails at start-up with one clear line
instead of misbehaving later.
"""

from __future__ import annotations

import os
from typing import Any
from urllib.parse import urlsplit

import dj_database_url
from django.core.exceptions import ImproperlyConfigured

TRUE_VALUES = ("true", "1", "yes", "on")
FALSE_VALUES = ("false", "0", "no", "off")
REDIS_SCHEMES = ("redis", "rediss", "unix")


def env_str(name: str, default: str | None = None) -> str | None:
    """The variable's value; an unset or empty variable gives ``default``."""
    value = os.environ.get(name, "")
    return value if value != "" else default


def env_bool(name: str, default: bool) -> bool:
    """true/false, 1/0, yes/no, on/off (any case); anything else is an error."""
    value = env_str(name)
    if value is None:
        return default
    if value.strip().lower() in TRUE_VALUES:
        return True
    if value.strip().lower() in FALSE_VALUES:
        return False
    raise ImproperlyConfigured(f"{name} must be true or false (or 1 or 0), got {value!r}")


def env_int(name: str, default: int, *, minimum: int | None = None) -> int:
    """A whole number, at least ``minimum`` when given."""
    value = env_str(name)
    if value is None:
        return default
    try:
        number = int(value.strip())
    except ValueError:
        raise ImproperlyConfigured(f"{name} must be a whole number, got {value!r}") from None
    if minimum is not None and number < minimum:
        raise ImproperlyConfigured(f"{name} must be >= {minimum}, got {value!r}")
    return number


def env_float(name: str, default: float, *, minimum: float | None = None) -> float:
    """A finite number, at least ``minimum`` when given."""
    value = env_str(name)
    if value is None:
        return default
    try:
        number = float(value.strip())
    except ValueError:
        raise ImproperlyConfigured(f"{name} must be a number, got {value!r}") from None
    if number != number or number in (float("inf"), float("-inf")):
        raise ImproperlyConfigured(f"{name} must be a finite number, got {value!r}")
    if minimum is not None and number < minimum:
        raise ImproperlyConfigured(f"{name} must be >= {minimum:g}, got {value!r}")
    return number


def env_list(name: str, default: list[str]) -> list[str]:
    """A comma-separated list; blanks around items are dropped, empty items are an error."""
    value = env_str(name)
    if value is None:
        return list(default)
    items = [item.strip() for item in value.split(",")]
    if any(not item for item in items):
        raise ImproperlyConfigured(f"{name} must be a comma-separated list, got {value!r}")
    return items


def env_choice(name: str, default: str, choices: tuple[str, ...]) -> str:
    """One of ``choices`` (compared in upper case, as log levels are written)."""
    value = env_str(name)
    if value is None:
        return default
    if value.strip().upper() not in choices:
        raise ImproperlyConfigured(f"{name} must be one of {', '.join(choices)}, got {value!r}")
    return value.strip().upper()


def env_database(name: str, default: str, *, prepared_statements: bool = True) -> dict[str, Any]:
    """A DATABASES entry from a URL dj-database-url understands (postgres://, sqlite:///...).

    ``prepared_statements``: on PostgreSQL, bind parameters on the server and let psycopg
    prepare a statement run five times on a connection, so that the same query (a run read
    under load, with its project check) is planned once per connection instead of once per
    request. A transaction-pooling PgBouncer without prepared-statement support needs it off.
    """
    url = env_str(name, default)
    try:
        config = dj_database_url.parse(url, conn_max_age=60, conn_health_checks=True)
    except ValueError as exc:
        raise ImproperlyConfigured(
            f"{name} is not a usable database URL ({exc}): {url!r}"
        ) from None
    if not config.get("ENGINE"):
        raise ImproperlyConfigured(f"{name} is not a usable database URL: {url!r}")
    if prepared_statements and config["ENGINE"] == "django.db.backends.postgresql":
        # a copy: dj-database-url may hand out the same OPTIONS dict to every call
        options = config["OPTIONS"] = dict(config.get("OPTIONS") or {})
        options.setdefault("server_side_binding", True)
        options.setdefault("prepare_threshold", 5)
    if config["ENGINE"] == "django.db.backends.sqlite3":
        # SQLite does not pool connections across threads the way a server does.
        config["CONN_MAX_AGE"] = 0
        # The in-process job runner writes from its own thread; wait for the lock rather than
        # failing a request with "database is locked".
        config.setdefault("OPTIONS", {}).setdefault("timeout", 20)
    return config


def env_redis_url(name: str) -> str | None:
    """A redis://, rediss:// or unix:// URL, or None when unset (then jobs run in-process)."""
    url = env_str(name)
    if url is None:
        return None
    parts = urlsplit(url)
    if parts.scheme not in REDIS_SCHEMES or not (parts.netloc or parts.path):
        raise ImproperlyConfigured(
            f"{name} must be a redis://, rediss:// or unix:// URL, got {url!r}"
        )
    return url


def env_secret_key(name: str, *, debug: bool, dev_default: str) -> str:
    """The secret key; the development default is only allowed when DEBUG is on."""
    value = env_str(name)
    if value is not None:
        return value
    if debug:
        return dev_default
    raise ImproperlyConfigured(f"{name} must be set when DEBUG is false")
