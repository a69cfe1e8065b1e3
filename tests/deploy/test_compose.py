"""docker/compose.yaml and docker/Dockerfile cannot be run here (no Docker engine), so their
content is checked against the settings: services, commands, health checks, volumes, and
environment variables that are exactly ones evstudy/settings.py reads."""

from __future__ import annotations

import ast
import re
import shlex
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
COMPOSE = ROOT / "docker" / "compose.yaml"
DOCKERFILE = ROOT / "docker" / "Dockerfile"
APP_SERVICES = ("migrate", "web", "worker")
# What a deployment must set; each has a development default that is wrong in production.
DEPLOYMENT_VARIABLES = {"DATABASE_URL", "REDIS_URL", "SECRET_KEY", "DEBUG", "ALLOWED_HOSTS"}


def settings_variables() -> set[str]:
    """Names passed to the evstudy.env helpers (env_bool("DEBUG", ...)) in settings.py."""
    tree = ast.parse((ROOT / "evstudy" / "settings.py").read_text())
    names = set()
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id.startswith("env_")
            and node.args
            and isinstance(node.args[0], ast.Constant)
        ):
            names.add(node.args[0].value)
    return names


@pytest.fixture(scope="module")
def compose() -> dict:
    return yaml.safe_load(COMPOSE.read_text())


@pytest.fixture(scope="module")
def services(compose) -> dict:
    return compose["services"]


def command_of(service: dict) -> list[str]:
    command = service["command"]
    return shlex.split(command) if isinstance(command, str) else list(command)


def test_it_reads_the_settings_variables_it_checks_against():
    names = settings_variables()
    assert names >= DEPLOYMENT_VARIABLES
    assert {"SECURE_SSL_REDIRECT", "SECURE_HSTS_SECONDS", "CSRF_TRUSTED_ORIGINS"} <= names


def test_it_has_web_workers_postgres_redis_and_a_migrate_step(services):
    assert set(services) == {"migrate", "web", "worker", "postgres", "redis"}
    for name in APP_SERVICES:
        assert services[name]["build"] == {"context": "..", "dockerfile": "docker/Dockerfile"}
    assert len({services[name]["image"] for name in APP_SERVICES}) == 1


def test_it_runs_gunicorn_on_the_web_service(services):
    command = command_of(services["web"])
    assert command[:2] == ["gunicorn", "evstudy.wsgi:application"]
    assert command[command.index("--bind") + 1] == "0.0.0.0:8000"
    assert any(port.endswith(":8000") for port in services["web"]["ports"])


def test_it_runs_celery_workers_on_the_simulations_queue_that_scale(services):
    worker = services["worker"]
    command = command_of(worker)
    assert command[:4] == ["celery", "-A", "evstudy", "worker"]
    assert command[command.index("-Q") + 1] == "simulations"
    # `docker compose up --scale worker=N` needs both of these absent
    assert "container_name" not in worker
    assert "ports" not in worker


def test_it_migrates_and_loads_the_reference_data_once_before_web_and_workers(services):
    script = " ".join(command_of(services["migrate"]))
    assert "manage.py migrate --no-input" in script
    assert "manage.py load_reference_data" in script
    assert services["migrate"]["restart"] == "no"
    for name in ("web", "worker"):
        depends = services[name]["depends_on"]
        assert depends["migrate"] == {"condition": "service_completed_successfully"}


def test_it_starts_nothing_before_postgres_and_redis_are_healthy(services):
    for name in APP_SERVICES:
        depends = services[name]["depends_on"]
        assert depends["postgres"] == {"condition": "service_healthy"}
        assert depends["redis"] == {"condition": "service_healthy"}


def test_it_checks_the_health_of_every_long_running_service(services):
    for name in ("web", "worker", "postgres", "redis"):
        check = services[name]["healthcheck"]
        assert check["test"][0] in ("CMD", "CMD-SHELL")
        assert {"interval", "timeout", "retries"} <= set(check)
    assert any("/healthz" in part for part in services["web"]["healthcheck"]["test"])
    assert "inspect ping" in services["worker"]["healthcheck"]["test"][1]
    assert "pg_isready" in services["postgres"]["healthcheck"]["test"][1]
    assert services["redis"]["healthcheck"]["test"][1:] == ["redis-cli", "ping"]


def test_it_keeps_the_data_of_postgres_and_redis_in_named_volumes(compose, services):
    assert set(compose["volumes"]) == {"postgres-data", "redis-data"}
    assert "postgres-data:/var/lib/postgresql/data" in services["postgres"]["volumes"]
    assert "redis-data:/data" in services["redis"]["volumes"]
    assert "--appendonly" in command_of(services["redis"])


@pytest.mark.parametrize("name", APP_SERVICES)
def test_it_sets_only_variables_the_settings_read_and_all_a_deployment_needs(services, name):
    environment = services[name]["environment"]
    unknown = set(environment) - settings_variables()
    assert not unknown, f"{name} sets variables the settings never read: {sorted(unknown)}"
    missing = DEPLOYMENT_VARIABLES - set(environment)
    assert not missing, f"{name} leaves required variables unset: {sorted(missing)}"


@pytest.mark.parametrize("name", APP_SERVICES)
def test_it_points_the_app_at_its_own_services_in_production_mode(services, name):
    environment = services[name]["environment"]
    assert environment["DEBUG"] == "false"
    assert environment["DATABASE_URL"].startswith("postgres://")
    assert "@postgres:5432/" in environment["DATABASE_URL"]
    assert environment["REDIS_URL"] == "redis://redis:6379/0"
    # compose refuses to start without a secret key rather than falling back to one
    assert re.fullmatch(r"\$\{SECRET_KEY:\?.+\}", environment["SECRET_KEY"])


def test_it_builds_one_image_from_pyproject_that_runs_gunicorn_as_a_user():
    lines = [
        line.strip()
        for line in re.sub(r"\\\n", " ", DOCKERFILE.read_text()).splitlines()
        if line.strip() and not line.strip().startswith("#")
    ]
    instructions = [(line.split()[0].upper(), line.split(None, 1)[1]) for line in lines]
    assert instructions[0] == ("FROM", "python:3.11-slim")
    runs = " ".join(args for op, args in instructions if op == "RUN")
    assert "pip install -e ." in runs
    assert "manage.py collectstatic --no-input" in runs
    copies = [args for op, args in instructions if op == "COPY"]
    assert any(args.split()[0] in (".", "pyproject.toml") for args in copies)
    users = [args for op, args in instructions if op == "USER"]
    assert users and users[-1] not in ("root", "0")
    (cmd,) = [args for op, args in instructions if op == "CMD"]
    assert ast.literal_eval(cmd)[:2] == ["gunicorn", "evstudy.wsgi:application"]
    assert not [op for op, _ in instructions if op == "ENTRYPOINT"]


def test_it_keeps_the_local_environment_out_of_the_image():
    ignored = (ROOT / ".dockerignore").read_text().split()
    assert {".git", ".venv", "/db.sqlite3", "/staticfiles", ".env"} <= set(ignored)
