#!/usr/bin/env bash
# Install the project into .venv and run every check: lint, migrations, the test suite.
# DATABASE_URL selects the database (SQLite in the project folder when unset).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[test]'
.venv/bin/ruff check .
.venv/bin/ruff format --check .
if [ -f manage.py ]; then
  .venv/bin/python manage.py makemigrations --check --dry-run
fi
exec .venv/bin/python -m pytest "$@"
