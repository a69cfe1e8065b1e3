"""The Celery application; configured from Django settings (the CELERY_* names).

Tasks live in each app's tasks.py and are found by autodiscovery. Without REDIS_URL the
settings make every task run eagerly in the calling process.
"""

import os

from celery import Celery

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "evstudy.settings")

app = Celery("evstudy")
app.config_from_object("django.conf:settings", namespace="CELERY")
app.autodiscover_tasks()
