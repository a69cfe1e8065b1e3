"""Jobs: simulation runs, validations and calibrations, claimed and executed by one protocol.


The database is the source of truth; the broker (Celery on Redis) or the in-process runner only
carries run ids. Rows are created first and dispatched with ``transaction.on_commit``, so a
worker never looks for a row that is not committed yet.

Claim protocol (every step a conditional UPDATE, so two processes never both win):

- A QUEUED run is claimed by ``filter(id=..., status=QUEUED).update(status=RUNNING, ...)``; the
  claim draws a new ``claim_token``, adds one to ``attempts`` and records ``claimed_at`` and the
  claiming process (``worker`` = host:pid).
- Only the holder of the current token may report progress or store the outcome: the final
  write locks the row filtered on the token and stores results, series and status in one
  transaction. An attempt whose claim was taken over writes nothing, so results are never
  duplicated.
- A message delivered again (worker killed: Celery requeues it, or Redis restores it after the
  visibility timeout) finds the run RUNNING. It takes the claim over only when the previous
  attempt cannot still be running: its process is gone (same host, pid no longer alive), or
  the claim is older than the hard time limit plus a grace (Celery would have killed it by
  then). Otherwise it asks to be retried once that moment has passed.
- After SIMULATION_MAX_ATTEMPTS claims a lost run is marked failed instead of taken over, so a
  run that kills its worker every time ends instead of looping.
- ``recover_runs`` applies the same rule to every RUNNING row (and, for the in-process runner,
  re-dispatches QUEUED rows left by a stopped process): ``manage.py recover_runs`` and the
  in-process runner's start call it.

A study's status and progress follow from its runs (tradestudy.studies, on
:data:`tradestudy.jobs.runs.run_finished`), and so do a sweep's (tradestudy.sweeps).

The same protocol carries every job kind (:mod:`tradestudy.jobs.kinds`): a validation run
and a calibration (:mod:`tradestudy.validation`, :mod:`tradestudy.calibration`) are claimed,
taken over and recovered by the same functions, given their model; only what a claim executes
differs.

Modules: :mod:`~tradestudy.jobs.kinds` (the registry of job kinds), :mod:`~tradestudy.jobs.claims`
(claim, progress, recovery), :mod:`~tradestudy.jobs.transport` (Celery or the in-process
:mod:`~tradestudy.jobs.runner`) and :mod:`~tradestudy.jobs.runs` (a simulation run).
"""
