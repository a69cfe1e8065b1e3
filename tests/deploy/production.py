"""The production environment of the deployment tests: what docker/compose.yaml gives the web
process, with values of the right shape."""

from __future__ import annotations

import os

PRODUCTION_ENV = {
    "DEBUG": "false",
    # 64 characters, no repeats of a short pattern: what check --deploy asks of a real key
    "SECRET_KEY": "q8Zr3vLk0Xw7pT2mNc5bYh9sJd4fGa1eRu6iOo0lKj8HgFdSaPzXcVbNm2Lw4Er7",
    "ALLOWED_HOSTS": "evstudy.example.com",
    "CSRF_TRUSTED_ORIGINS": "https://evstudy.example.com",
    "SECURE_PROXY_SSL_HEADER": "true",
}
# Variables of the developer's shell that would change what is checked.
UNSET = ("DEBUG", "SECRET_KEY", "ALLOWED_HOSTS", "SECURE_SSL_REDIRECT", "SECURE_HSTS_SECONDS")


def production_environ(**overrides: str) -> dict[str, str]:
    env = {key: value for key, value in os.environ.items() if key not in UNSET}
    env.update(PRODUCTION_ENV)
    env.update(overrides)
    return env
