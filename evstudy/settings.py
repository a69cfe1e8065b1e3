"""Django settings for evstudy, read from environment variables.

The embedded default needs no variable at all: SQLite in the project folder, DEBUG on, jobs run
in-process. A deployment sets DATABASE_URL, REDIS_URL, SECRET_KEY, DEBUG=false and
ALLOWED_HOSTS; a bad value stops start-up with a message naming the variable (evstudy.env).
"""

from pathlib import Path

from django.core.exceptions import ImproperlyConfigured
from whitenoise.compress import Compressor

from evstudy.env import (
    env_bool,
    env_choice,
    env_database,
    env_float,
    env_int,
    env_list,
    env_redis_url,
    env_secret_key,
)
from evstudy.web.headers import immutable_vendor_headers

BASE_DIR = Path(__file__).resolve().parent.parent

DEBUG = env_bool("DEBUG", True)
SECRET_KEY = env_secret_key(
    "SECRET_KEY", debug=DEBUG, dev_default="dev-only-insecure-key-set-SECRET_KEY-in-production"
)
ALLOWED_HOSTS = env_list("ALLOWED_HOSTS", ["localhost", "127.0.0.1", "[::1]"])
# Origins allowed to POST forms over HTTPS from another host name, e.g. https://evstudy.example.
CSRF_TRUSTED_ORIGINS = env_list("CSRF_TRUSTED_ORIGINS", [])

# HTTPS and security headers: on by default when DEBUG is off. Behind a proxy that terminates
# TLS, set SECURE_PROXY_SSL_HEADER=true so X-Forwarded-Proto: https counts as secure (only when
# the proxy overwrites that header). /healthz answers before the redirect (evstudy.health).
SECURE_SSL_REDIRECT = env_bool("SECURE_SSL_REDIRECT", not DEBUG)
SECURE_PROXY_SSL_HEADER = (
    ("HTTP_X_FORWARDED_PROTO", "https") if env_bool("SECURE_PROXY_SSL_HEADER", False) else None
)
SESSION_COOKIE_SECURE = env_bool("SESSION_COOKIE_SECURE", not DEBUG)
CSRF_COOKIE_SECURE = env_bool("CSRF_COOKIE_SECURE", not DEBUG)
# Browsers remember HSTS for this long; a first deployment may start with a few minutes.
SECURE_HSTS_SECONDS = env_int("SECURE_HSTS_SECONDS", 0 if DEBUG else 31_536_000, minimum=0)
SECURE_HSTS_INCLUDE_SUBDOMAINS = env_bool("SECURE_HSTS_INCLUDE_SUBDOMAINS", not DEBUG)
# The header's preload flag only allows a submission to the browsers' preload list.
SECURE_HSTS_PRELOAD = env_bool("SECURE_HSTS_PRELOAD", not DEBUG)
SECURE_CONTENT_TYPE_NOSNIFF = True
SECURE_REFERRER_POLICY = "same-origin"
X_FRAME_OPTIONS = "DENY"

INSTALLED_APPS = [
    "django.contrib.admin",
    "django.contrib.auth",
    "django.contrib.contenttypes",
    "django.contrib.sessions",
    "django.contrib.messages",
    # runserver leaves static files to WhiteNoise too, so it sends the same headers and
    # compressed variants as a deployment.
    "whitenoise.runserver_nostatic",
    "django.contrib.staticfiles",
    "rest_framework",
    "drf_spectacular",
    # Swagger UI and Redoc as static files of the app (/api/v1/docs/, /api/v1/redoc/), no CDN.
    "drf_spectacular_sidecar",
    "evstudy.api",
    "evstudy.projects",
    "evstudy.web",
    "tradestudy",
    "requirements_db",
]

MIDDLEWARE = [
    # First: probes are answered before the host check and the HTTPS redirect.
    "evstudy.health.HealthCheckMiddleware",
    "evstudy.log.RequestIdMiddleware",
    "django.middleware.security.SecurityMiddleware",
    "whitenoise.middleware.WhiteNoiseMiddleware",
    # After WhiteNoise, so the Server-Timing header measures pages, not static files.
    "evstudy.web.middleware.ServerTimingMiddleware",
    # The pages gzipped for a browser that accepts it (static files come compressed from
    # WhiteNoise, above); CSRF tokens are masked per response.
    "evstudy.web.middleware.PageGZipMiddleware",
    "django.contrib.sessions.middleware.SessionMiddleware",
    "django.middleware.common.CommonMiddleware",
    "django.middleware.csrf.CsrfViewMiddleware",
    "django.contrib.auth.middleware.AuthenticationMiddleware",
    "django.contrib.messages.middleware.MessageMiddleware",
    "django.middleware.clickjacking.XFrameOptionsMiddleware",
    "requirements_db.history.HistoryUserMiddleware",
]

ROOT_URLCONF = "evstudy.urls"
WSGI_APPLICATION = "evstudy.wsgi.application"

TEMPLATES = [
    {
        "BACKEND": "django.template.backends.django.DjangoTemplates",
        "DIRS": [],
        "APP_DIRS": True,
        "OPTIONS": {
            "context_processors": [
                "django.template.context_processors.request",
                "django.contrib.auth.context_processors.auth",
                "django.contrib.messages.context_processors.messages",
                "evstudy.web.context_processors.web",
            ],
        },
    },
]

DATABASES = {
    "default": env_database(
        "DATABASE_URL",
        f"sqlite:///{BASE_DIR / 'db.sqlite3'}",
        prepared_statements=env_bool("DATABASE_PREPARED_STATEMENTS", True),
    )
}
DEFAULT_AUTO_FIELD = "django.db.models.BigAutoField"

AUTH_PASSWORD_VALIDATORS = [
    {"NAME": "django.contrib.auth.password_validation.UserAttributeSimilarityValidator"},
    {"NAME": "django.contrib.auth.password_validation.MinimumLengthValidator"},
    {"NAME": "django.contrib.auth.password_validation.CommonPasswordValidator"},
    {"NAME": "django.contrib.auth.password_validation.NumericPasswordValidator"},
]

LANGUAGE_CODE = "en-us"
TIME_ZONE = "UTC"
USE_I18N = True
USE_TZ = True

STATIC_URL = "static/"
STATIC_ROOT = BASE_DIR / "staticfiles"
# With DEBUG, serve static files from the apps without collectstatic; in production from
# STATIC_ROOT (filled by collectstatic in the image build).
WHITENOISE_USE_FINDERS = DEBUG
WHITENOISE_AUTOREFRESH = DEBUG
# plotly.js comes from the installed plotly package (no CDN: a deployment may be offline),
# under a versioned path that is cached for a year.
STATICFILES_FINDERS = [
    "django.contrib.staticfiles.finders.FileSystemFinder",
    "django.contrib.staticfiles.finders.AppDirectoriesFinder",
    "evstudy.web.finders.PlotlyJsFinder",
]
WHITENOISE_ADD_HEADERS_FUNCTION = immutable_vendor_headers
# collectstatic writes gzip and brotli variants of the files; source maps (Swagger UI's and
# Redoc's) are only for a browser's developer tools, not worth compressing at build time.
WHITENOISE_SKIP_COMPRESS_EXTENSIONS = [*Compressor.SKIP_COMPRESS_EXTENSIONS, "map"]

LOGIN_URL = "login"
LOGIN_REDIRECT_URL = "home"
LOGOUT_REDIRECT_URL = "login"

# Production: hashed, compressed files with far-future caching (collectstatic writes the
# manifest); with DEBUG the plain storage, so no collectstatic is needed.
STORAGES = {
    "default": {"BACKEND": "django.core.files.storage.FileSystemStorage"},
    "staticfiles": {
        "BACKEND": "django.contrib.staticfiles.storage.StaticFilesStorage"
        if DEBUG
        else "whitenoise.storage.CompressedManifestStaticFilesStorage"
    },
}

# Logging: JSON lines on stdout when DEBUG is off (LOG_JSON switches it), each record with the
# request id (evstudy.log); one line per request at INFO.
LOG_JSON = env_bool("LOG_JSON", not DEBUG)
LOG_LEVEL = env_choice("LOG_LEVEL", "INFO", ("DEBUG", "INFO", "WARNING", "ERROR", "CRITICAL"))
LOGGING = {
    "version": 1,
    "disable_existing_loggers": False,
    "filters": {"request_id": {"()": "evstudy.log.RequestIdFilter"}},
    "formatters": {
        "json": {"()": "evstudy.log.JSONFormatter"},
        "text": {"format": "%(asctime)s %(levelname)s %(name)s %(message)s"},
    },
    "handlers": {
        "stdout": {
            "class": "logging.StreamHandler",
            "stream": "ext://sys.stdout",
            "filters": ["request_id"],
            "formatter": "json" if LOG_JSON else "text",
        }
    },
    "root": {"handlers": ["stdout"], "level": LOG_LEVEL},
    "loggers": {
        # runserver prints each request already; the per-request line is for deployments.
        "evstudy.request": {"level": LOG_LEVEL if LOG_JSON else "WARNING"},
    },
}

# Jobs: with REDIS_URL, Celery workers on any machine take runs from the "simulations" queue;
# without it, the in-process runner (tradestudy.jobs.runner, a queue and a daemon thread in the web
# process) calls the same job functions, so the embedded default needs no broker.
REDIS_URL = env_redis_url("REDIS_URL")
# Hard limit of one run; the soft limit a little earlier lets the run be marked failed cleanly.
SIMULATION_TIME_LIMIT_S = env_int("SIMULATION_TIME_LIMIT_S", 600, minimum=2)
# A claimed run may be taken over by another attempt after this many attempts at most; a run
# that keeps killing its worker is then marked failed instead of looping.
SIMULATION_MAX_ATTEMPTS = env_int("SIMULATION_MAX_ATTEMPTS", 3, minimum=1)
# Redis redelivers an unacknowledged message after the visibility timeout; above the hard limit
# so a run still within its limit is never handed to a second worker by the broker.
CELERY_VISIBILITY_TIMEOUT_S = env_int(
    "CELERY_VISIBILITY_TIMEOUT_S", SIMULATION_TIME_LIMIT_S + 60, minimum=1
)
if CELERY_VISIBILITY_TIMEOUT_S <= SIMULATION_TIME_LIMIT_S:
    raise ImproperlyConfigured(
        f"CELERY_VISIBILITY_TIMEOUT_S ({CELERY_VISIBILITY_TIMEOUT_S}) must be above "
        f"SIMULATION_TIME_LIMIT_S ({SIMULATION_TIME_LIMIT_S})"
    )
# Test-only: seconds every run sleeps after its claim, so the crash tests can kill a worker in
# the middle of a run. Never set in a deployment.
EVSTUDY_TEST_RUN_DELAY_S = env_float("EVSTUDY_TEST_RUN_DELAY_S", 0.0, minimum=0.0)

CELERY_BROKER_URL = REDIS_URL or "memory://"
CELERY_RESULT_BACKEND = REDIS_URL or "cache+memory://"
# The database holds job state and results; task return values are not kept.
CELERY_TASK_IGNORE_RESULT = True
CELERY_TASK_ACKS_LATE = True
CELERY_TASK_REJECT_ON_WORKER_LOST = True
CELERY_WORKER_PREFETCH_MULTIPLIER = 1
# A run in progress goes on when the broker connection is lost and stores its outcome (the
# database needs no broker); cancelling it could strand it as running when the broker comes
# back without its message. The claim protocol keeps a redelivery from running it twice.
CELERY_WORKER_CANCEL_LONG_RUNNING_TASKS_ON_CONNECTION_LOSS = False
CELERY_BROKER_CONNECTION_RETRY_ON_STARTUP = True
# Workers log through the LOGGING above (JSON lines in production) instead of Celery's own.
CELERY_WORKER_HIJACK_ROOT_LOGGER = False
CELERY_TASK_TIME_LIMIT = SIMULATION_TIME_LIMIT_S
CELERY_TASK_SOFT_TIME_LIMIT = max(
    1, SIMULATION_TIME_LIMIT_S - max(1, SIMULATION_TIME_LIMIT_S // 20)
)
CELERY_TASK_ROUTES = {"tradestudy.tasks.*": {"queue": "simulations"}}
CELERY_BROKER_TRANSPORT_OPTIONS = {
    "visibility_timeout": CELERY_VISIBILITY_TIMEOUT_S,
    # Sweep for abandoned messages often enough that one comes back soon after its
    # visibility timeout (the default sweep runs every 100 s).
    "unacked_restore_interval": max(1, min(10, CELERY_VISIBILITY_TIMEOUT_S // 10)),
    "unacked_restore_throttle": 1,
}
CELERY_TASK_SERIALIZER = "json"
CELERY_RESULT_SERIALIZER = "json"
CELERY_ACCEPT_CONTENT = ["json"]

REST_FRAMEWORK = {
    "DEFAULT_AUTHENTICATION_CLASSES": [
        "evstudy.api.authentication.TokenAuthentication",
        # The browser pages call the API with the session of the signed-in user.
        "rest_framework.authentication.SessionAuthentication",
    ],
    "DEFAULT_PERMISSION_CLASSES": [
        "rest_framework.permissions.IsAuthenticated",
        "evstudy.api.permissions.ProjectRole",
    ],
    "DEFAULT_PAGINATION_CLASS": "evstudy.api.pagination.PageNumberPagination",
    "DEFAULT_FILTER_BACKENDS": [
        "evstudy.api.filters.ProjectFilterBackend",
        "evstudy.api.filters.QueryParamFilterBackend",
    ],
    "DEFAULT_RENDERER_CLASSES": [
        "rest_framework.renderers.JSONRenderer",
        "rest_framework.renderers.BrowsableAPIRenderer",
    ],
    "DEFAULT_SCHEMA_CLASS": "drf_spectacular.openapi.AutoSchema",
    "EXCEPTION_HANDLER": "evstudy.api.exceptions.exception_handler",
    "TEST_REQUEST_DEFAULT_FORMAT": "json",
}
SPECTACULAR_SETTINGS = {
    "TITLE": "evstudy API",
    "DESCRIPTION": "EV architecture trade studies and requirements traceability",
    "VERSION": "1",
    "SCHEMA_PATH_PREFIX": "/api/v1/",
    "SERVE_PERMISSIONS": ["rest_framework.permissions.AllowAny"],
    "SERVE_AUTHENTICATION": [],
    "COMPONENT_SPLIT_REQUEST": True,
    # /api/v1/docs/ and /api/v1/redoc/ load Swagger UI and Redoc from drf-spectacular-sidecar.
    "SWAGGER_UI_DIST": "SIDECAR",
    "SWAGGER_UI_FAVICON_HREF": "SIDECAR",
    "REDOC_DIST": "SIDECAR",
    # No validator badge: it would be a request to another host.
    "SWAGGER_UI_SETTINGS": {"deepLinking": True, "validatorUrl": None},
    "POSTPROCESSING_HOOKS": [
        "drf_spectacular.hooks.postprocess_schema_enums",
        "evstudy.api.schema.document_error_responses",
    ],
    "ENUM_NAME_OVERRIDES": {
        "RunStatusEnum": "tradestudy.choices.RunStatus",
        "SimTestEnum": "tradestudy.choices.TEST_CHOICES",
        "StrategyEnum": "tradestudy.choices.STRATEGY_CHOICES",
        "VerificationStatusEnum": "requirements_db.choices.VerificationStatus",
    },
}
