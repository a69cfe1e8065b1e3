"""The in-process job runner: without REDIS_URL, jobs (runs, validations, calibrations) are
executed by a daemon thread of the process that submitted them.

It calls the same job function as the Celery task (tradestudy.jobs.claims.process), so the claim,
the progress and the stored results are the same; only the transport differs. The queue lives
in memory, so on its first use in a process the runner re-dispatches the runs a stopped
process left queued or running (tradestudy.jobs.claims.recover).
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Iterable
from typing import Any

from django.db import close_old_connections, connections

from tradestudy.jobs import claims

logger = logging.getLogger(__name__)


class InProcessRunner:
    """A FIFO of (job kind, id) and one daemon thread that processes them in order."""

    def __init__(self) -> None:
        self._queue: queue.Queue[Any] = queue.Queue()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._recovered = False

    def submit(self, run_ids: Iterable[Any], kind: str = "run") -> None:
        for run_id in run_ids:
            self._queue.put((kind, run_id))
        self._ensure_started()

    def _ensure_started(self) -> None:
        with self._lock:
            if self._thread is not None and self._thread.is_alive():
                return
            self._thread = threading.Thread(target=self._loop, name="evstudy-runner", daemon=True)
            self._thread.start()

    def _loop(self) -> None:
        if not self._recovered:
            self._recovered = True
            try:
                claims.recover(self.submit, requeue_queued=True)
            except Exception:  # a recovery problem must not stop new runs from running
                logger.exception("recovering runs of a previous process failed")
            finally:
                connections.close_all()
        while True:
            kind, run_id = self._queue.get()
            try:
                outcome = claims.process(run_id, kind)
                if outcome.retry_after_s is not None:
                    timer = threading.Timer(
                        outcome.retry_after_s, self.submit, args=([run_id], kind)
                    )
                    timer.daemon = True
                    timer.start()
            except Exception:
                logger.exception("%s %s could not be processed", kind, run_id)
            finally:
                if self._queue.empty():
                    # Idle: give the connection back rather than hold it open for nothing.
                    connections.close_all()
                else:
                    close_old_connections()
                self._queue.task_done()

    def join(self, timeout_s: float) -> bool:
        """Wait until every submitted run has been processed; False on timeout."""
        deadline = time.monotonic() + timeout_s
        with self._queue.all_tasks_done:
            while self._queue.unfinished_tasks:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._queue.all_tasks_done.wait(remaining)
        return True


runner = InProcessRunner()
