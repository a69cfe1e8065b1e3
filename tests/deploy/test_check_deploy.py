"""``manage.py check --deploy`` is clean with the production environment, and refuses what a
deployment must not run with."""

import subprocess
import sys
from pathlib import Path

from tests.deploy.production import production_environ

ROOT = Path(__file__).resolve().parents[2]


def check_deploy(**overrides):
    return subprocess.run(
        [sys.executable, "manage.py", "check", "--deploy", "--fail-level", "WARNING"],
        cwd=ROOT,
        env=production_environ(**overrides),
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_it_identifies_no_issues_with_the_production_environment():
    done = check_deploy()
    assert done.returncode == 0, done.stdout + done.stderr
    assert "System check identified no issues" in done.stdout
    assert "WARNINGS" not in done.stdout + done.stderr


def test_it_warns_when_https_is_switched_off():
    done = check_deploy(SECURE_SSL_REDIRECT="false", SECURE_HSTS_SECONDS="0")
    assert done.returncode != 0
    assert "security.W008" in done.stderr + done.stdout
    assert "security.W004" in done.stderr + done.stdout
