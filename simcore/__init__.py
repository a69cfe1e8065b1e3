"""simcore: the simulation core of the EV powertrain trade-study tool.

Plain Python + numpy/scipy; no web framework. The public entry points:

- :func:`parse_spec` / :func:`load_spec` validate a vehicle-spec/1 document;
- :func:`run_test` runs a test procedure and returns the command line's JSON figures;
- :func:`simulate` runs a vehicle over a cycle and returns the raw time series;
- :func:`nccp` and :func:`correlation_coefficient` compare logged and simulated signals;
- :func:`run_scenario` runs a PSC logic scenario (power moding, range select, torque gate).
"""

from .correlation import correlation_coefficient, nccp
from .cycles import Cycle, builtin_cycle, load_cycle_csv, parse_cycle_csv
from .errors import CycleError, SimcoreInputError, SpecError
from .procedures import run_test
from .scenario_run import run_scenario
from .simulate import SimResult, simulate
from .spec import VehicleSpec, load_spec, parse_spec
from .vehicle import Vehicle

__version__ = "0.2.0"

__all__ = [
    "Cycle",
    "CycleError",
    "SimResult",
    "SimcoreInputError",
    "SpecError",
    "Vehicle",
    "VehicleSpec",
    "__version__",
    "builtin_cycle",
    "correlation_coefficient",
    "load_cycle_csv",
    "load_spec",
    "nccp",
    "parse_cycle_csv",
    "parse_spec",
    "run_scenario",
    "run_test",
    "simulate",
]
