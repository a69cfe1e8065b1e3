#!/usr/bin/env bash
set -euo pipefail
# usage: scripts/migration_data_check.sh [COMMIT]  (default: the previous commit of main)
# A PostgreSQL database is made by COMMIT's migrations, reference data and reference study,
# then migrated by this tree; its rows (every table but django_migrations) must not change.
WORK=$(mktemp -d)
data_rows() {
  grep -v -e '^--' -e '^SET ' -e '^SELECT pg_catalog' -e 'django_migrations' \
    -e '^\\restrict' -e '^\\unrestrict' | sort
}
OLD=${1:-HEAD~1}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DB=evstudy_migrate_check
PY="$ROOT/.venv/bin/python"
psql -h 127.0.0.1 -U postgres -qc "DROP DATABASE IF EXISTS $DB" -qc "CREATE DATABASE $DB"
export DATABASE_URL=postgres://postgres@127.0.0.1:5432/$DB
git -C "$ROOT" worktree add -f -q "$WORK/old" "$OLD"
cd "$WORK/old"
$PY manage.py migrate -v0
$PY manage.py load_reference_data >/dev/null
$PY manage.py run_reference_study --study "Reference study" >/dev/null
pg_dump -h 127.0.0.1 -U postgres --data-only --column-inserts --no-owner $DB | data_rows > "$WORK/before.sql"
cd "$ROOT"
$PY manage.py migrate -v1 | tail -4
pg_dump -h 127.0.0.1 -U postgres --data-only --column-inserts --no-owner $DB | data_rows > "$WORK/after.sql"
echo "rows before: $(grep -c '^INSERT' "$WORK/before.sql"), after: $(grep -c '^INSERT' "$WORK/after.sql")"
if cmp -s "$WORK/before.sql" "$WORK/after.sql"; then
  echo "data identical"
else
  echo "DATA DIFFERS"; diff "$WORK/before.sql" "$WORK/after.sql" | head -20; status=1
fi
git -C "$ROOT" worktree remove --force "$WORK/old"
exit "${status:-0}"
