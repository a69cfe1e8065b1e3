# One image for the web process (the default command, gunicorn) and the Celery workers
# (compose.yaml gives them their command). Build from the repository root:
#     docker build -f docker/Dockerfile -t evstudy .
FROM python:3.11-slim

# gunicorn reads GUNICORN_CMD_ARGS too; a deployment may override it in the environment.
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    DJANGO_SETTINGS_MODULE=evstudy.settings \
    GUNICORN_CMD_ARGS="--workers 2 --timeout 60 --graceful-timeout 30" \
    MPLCONFIGDIR=/tmp/matplotlib

# Pango, HarfBuzz and a font: what WeasyPrint needs to lay out the trade-study report as a PDF.
RUN apt-get update \
    && apt-get install -y --no-install-recommends \
        libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz-subset0 fonts-dejavu-core \
    && rm -rf /var/lib/apt/lists/*

RUN groupadd --system --gid 1000 evstudy \
    && useradd --system --uid 1000 --gid evstudy --home-dir /app --shell /usr/sbin/nologin evstudy

WORKDIR /app
# The pinned dependencies of pyproject.toml (gunicorn and whitenoise among them), installed
# with the project itself in editable mode so BASE_DIR stays /app (fixtures/, staticfiles/).
COPY . /app
RUN pip install -e . \
    && rm -rf /app/staticfiles \
    && DEBUG=false SECRET_KEY=collectstatic-at-build-only python manage.py collectstatic --no-input \
    && python -m compileall -q simcore evstudy tradestudy requirements_db

USER evstudy
EXPOSE 8000

CMD ["gunicorn", "evstudy.wsgi:application", "--bind", "0.0.0.0:8000"]
