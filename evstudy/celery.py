"""The Celery application; configured from Django settings (the CELERY_* names).

Tasks live in each app's tasks.py and are found by autodiscovery. Workers consume the
``simulations`` queue: ``celery -A evstudy worker -Q simulations``. Without REDIS_URL no worker
is needed: tradestudy.jobs.runner runs the same job functions in the web process.
"""

import logging
import os

from celery import Celery, bootsteps

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "evstudy.settings")

logger = logging.getLogger(__name__)

app = Celery("evstudy")
app.config_from_object("django.conf:settings", namespace="CELERY")
app.autodiscover_tasks()


class RecoverRunsOnConnect(bootsteps.StartStopStep):
    """Each time a worker's consumer (re)connects to the broker, re-dispatch the queued runs
    and recover the lost ones (tradestudy.jobs.transport.recover_runs).

    A broker that restarted without its data (or lost it) holds no message for the runs still
    queued in the database, and nothing else would send them again. A run dispatched twice is
    claimed once, so a message that did survive costs only a redelivery.
    """

    requires = {"celery.worker.consumer.tasks:Tasks"}

    def start(self, consumer) -> None:
        from tradestudy.jobs import transport

        try:
            found = transport.recover_runs(requeue_queued=True)
        except Exception:  # the worker must consume even if the database is briefly away
            logger.exception("recovering runs on connecting to the broker failed")
            return
        logger.info(
            "on connecting: %d queued runs dispatched again, %d lost runs failed",
            len(found["dispatched"]),
            len(found["failed"]),
        )


app.steps["consumer"].add(RecoverRunsOnConnect)
