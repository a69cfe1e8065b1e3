#!/usr/bin/env bash
# The main job: install into .venv, migrate, load the shipped reference data, run the reference
# study through simcore and the shipped sweep (about a second), then serve the site on
# http://127.0.0.1:8000/ (admin at /admin/).
# DATABASE_URL selects the database (SQLite db.sqlite3 in the project folder when unset).
# Set EVSTUDY_NO_SERVER=1 to stop after the study (for timing and scripts).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q -e .
.venv/bin/python manage.py migrate --no-input -v 0
.venv/bin/python manage.py load_reference_data
.venv/bin/python manage.py run_reference_study
.venv/bin/python manage.py run_sweep
if [ "${EVSTUDY_NO_SERVER:-0}" = "1" ]; then
  exit 0
fi
if [ -z "${DJANGO_SUPERUSER_PASSWORD:-}" ]; then
  echo "Create an admin login with: .venv/bin/python manage.py createsuperuser"
fi
exec .venv/bin/python manage.py runserver 127.0.0.1:8000
