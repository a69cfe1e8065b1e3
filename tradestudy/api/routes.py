"""Every tradestudy feature's viewsets (``<feature>/api.py``), in the order evstudy.api.urls
registers them on its router."""

from tradestudy.architectures.api import ROUTES as ARCHITECTURES
from tradestudy.calibration.api import ROUTES as CALIBRATION
from tradestudy.jobs.api import ROUTES as RUNS
from tradestudy.library.api import ROUTES as LIBRARY
from tradestudy.risk.api import ROUTES as RISK
from tradestudy.studies.api import ROUTES as STUDIES
from tradestudy.sweeps.api import ROUTES as SWEEPS
from tradestudy.validation.api import ROUTES as VALIDATION

ROUTES = [
    *LIBRARY,
    *ARCHITECTURES,
    *RUNS,
    *STUDIES,
    *RISK,
    *VALIDATION,
    *CALIBRATION,
    *SWEEPS,
]
