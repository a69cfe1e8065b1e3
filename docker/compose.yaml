# web (gunicorn + whitenoise), Celery worker(s), PostgreSQL and Redis, from one image.
#
#     cd docker && SECRET_KEY=... docker compose up -d --build --scale worker=3
#
# Values come from the shell or a docker/.env file; see README "Deployment". The web port is
# published on the host (WEB_PORT, 8000); put a TLS-terminating proxy in front of it.

name: evstudy

x-app: &app
  image: evstudy:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  restart: unless-stopped
  environment: &app-environment
    DATABASE_URL: postgres://evstudy:${POSTGRES_PASSWORD:-evstudy}@postgres:5432/evstudy
    REDIS_URL: redis://redis:6379/0
    SECRET_KEY: ${SECRET_KEY:?set SECRET_KEY (50+ random characters) in the shell or docker/.env}
    DEBUG: "false"
    ALLOWED_HOSTS: ${ALLOWED_HOSTS:-localhost,127.0.0.1}
    CSRF_TRUSTED_ORIGINS: ${CSRF_TRUSTED_ORIGINS:-}
    SECURE_SSL_REDIRECT: ${SECURE_SSL_REDIRECT:-true}
    SECURE_PROXY_SSL_HEADER: ${SECURE_PROXY_SSL_HEADER:-true}
    SESSION_COOKIE_SECURE: ${SESSION_COOKIE_SECURE:-true}
    CSRF_COOKIE_SECURE: ${CSRF_COOKIE_SECURE:-true}
    SECURE_HSTS_SECONDS: ${SECURE_HSTS_SECONDS:-31536000}
    SIMULATION_TIME_LIMIT_S: ${SIMULATION_TIME_LIMIT_S:-600}
    SIMULATION_MAX_ATTEMPTS: ${SIMULATION_MAX_ATTEMPTS:-3}
    LOG_LEVEL: ${LOG_LEVEL:-INFO}
  depends_on: &app-depends-on
    postgres:
      condition: service_healthy
    redis:
      condition: service_healthy

services:
  # One-shot: migrate and load the reference data (running it again changes nothing), then exit.
  migrate:
    <<: *app
    restart: "no"
    command: ["sh", "-c", "python manage.py migrate --no-input && python manage.py load_reference_data"]

  web:
    <<: *app
    command:
      - gunicorn
      - evstudy.wsgi:application
      - --bind
      - 0.0.0.0:8000
      - --workers
      - "${WEB_WORKERS:-2}"
    ports:
      - "${WEB_PORT:-8000}:8000"
    depends_on:
      <<: *app-depends-on
      migrate:
        condition: service_completed_successfully
    healthcheck:
      test:
        - CMD
        - python
        - -c
        - "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=5)"
      interval: 15s
      timeout: 10s
      retries: 3
      start_period: 20s

  # Scale with `docker compose up --scale worker=N`: no container name, no published port.
  worker:
    <<: *app
    command:
      - celery
      - -A
      - evstudy
      - worker
      - -Q
      - simulations
      - --concurrency
      - "${WORKER_CONCURRENCY:-2}"
      - -l
      - info
    # A stopping worker finishes the run it holds; one killed later is redelivered after the
    # visibility timeout.
    stop_grace_period: 60s
    depends_on:
      <<: *app-depends-on
      migrate:
        condition: service_completed_successfully
    healthcheck:
      test: ["CMD-SHELL", "celery -A evstudy inspect ping --destination celery@$$HOSTNAME --timeout 10"]
      interval: 30s
      timeout: 20s
      retries: 3
      start_period: 30s

  postgres:
    image: postgres:16
    restart: unless-stopped
    environment:
      POSTGRES_DB: evstudy
      POSTGRES_USER: evstudy
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-evstudy}
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U evstudy -d evstudy"]
      interval: 5s
      timeout: 5s
      retries: 10

  # The broker keeps queued run ids on disk (append-only file), so a restart loses none.
  redis:
    image: redis:7
    restart: unless-stopped
    command: ["redis-server", "--appendonly", "yes"]
    volumes:
      - redis-data:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 5s
      retries: 10

volumes:
  postgres-data:
  redis-data:
