"""The Celery application; configured from Django settings (the CELERY_* names).

Tasks live in each app's tasks.py and are found by autodiscovery. Workers consume the
``simulations`` queue: ``celery -A evstudy worker -Q simulations``. Without REDIS_URL no worker
is needed: tradestudy.runner runs the same job functions in the web process.
"""

import os

from celery import Celery

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "evstudy.settings")

app = Celery("evstudy")
app.config_from_object("django.conf:settings", namespace="CELERY")
app.autodiscover_tasks()
