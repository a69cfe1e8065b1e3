"""Model validation against a logged drive (docs/model.md section 6).

The architecture is run on the logged speed trace (on the log's own time base, or resampled to a
uniform step), and each logged signal is compared with its simulated counterpart: NCCP and
Pearson's r (:mod:`simcore.correlation`), the bias and the RMS and largest errors. The result
holds the overlays (time, logged, simulated) for plots and serialises to JSON with
:meth:`ValidationResult.to_dict`. A requirement such as "NCCP >= 0.85 on every signal" is checked
against :attr:`ValidationResult.nccp_min`.

Aligning the two: the simulation's per-step values (motor torque, battery current and voltage)
hold over a step, so they are interpolated at the step midpoints onto the log's sample times;
SoC is a per-sample value. When the log has SoC, the run starts at the logged initial SoC (not
the spec's), since the voltage and the SoC trace depend on it.
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field

import numpy as np

from .correlation import correlation_coefficient, nccp
from .cycles import Cycle
from .errors import SimcoreInputError
from .logdata import LOG_SIGNALS, SINGLE_UNIT_TORQUE, LoggedDrive
from .procedures import energy_cycle
from .reporting import json_safe
from .simulate import SimResult
from .spec import VehicleSpec, parse_spec
from .strategies import make_strategy
from .units import J_PER_KWH, MILE_M, MPS_TO_MPH
from .vehicle import Vehicle

# Logged signal -> the simulation series it is compared with (per step unless per sample).
SIMULATED_SERIES = {
    "motor_torque_front_nm": "motor_torque_front_nm",
    "motor_torque_rear_nm": "motor_torque_rear_nm",
    "battery_current_a": "battery_current_a",
    "battery_voltage_v": "battery_voltage_v",
    "soc": "soc",
}
SAMPLE_SERIES = ("soc",)


def as_document(spec: VehicleSpec | dict) -> dict:
    """The vehicle-spec/1 document of a parsed spec, or the document itself."""
    return spec.document if isinstance(spec, VehicleSpec) else spec


def _resolve_signal(name: str, vehicle: Vehicle) -> str:
    """The simulation series a logged signal is compared with, for this vehicle."""
    if name == SINGLE_UNIT_TORQUE:
        if len(vehicle.units) != 1:
            raise SimcoreInputError(
                "log: motor_torque_nm is for a vehicle with one drive unit; this one has "
                f"{len(vehicle.units)} (log motor_torque_front_nm and motor_torque_rear_nm)"
            )
        return f"motor_torque_{next(iter(vehicle.units))}_nm"
    series = SIMULATED_SERIES[name]
    for axle in ("front", "rear"):
        if series == f"motor_torque_{axle}_nm" and axle not in vehicle.units:
            raise SimcoreInputError(f"log: {name} logged but the vehicle has no {axle} drive unit")
    return series


def _at_log_times(res: SimResult, series: str, time_s: np.ndarray) -> np.ndarray:
    values = res.series[series]
    if series in SAMPLE_SERIES:
        return np.interp(time_s, res.time_s, values)
    mid = 0.5 * (res.time_s[1:] + res.time_s[:-1])
    return np.interp(time_s, mid, values)


def run_on_log(
    spec: VehicleSpec | dict,
    log: LoggedDrive,
    strategy: str | None = None,
    regen: bool | None = None,
    resample_s: float | None = None,
) -> tuple[SimResult, dict[str, np.ndarray]]:
    """Run the architecture on the logged speed trace; the simulated signals at the log's times.

    Parameters
    ----------
    spec : VehicleSpec or dict
        The architecture (a parsed spec or a vehicle-spec/1 document).
    log : LoggedDrive
        The logged drive; its speed trace and grade drive the simulation.
    strategy, regen : optional
        Override the spec's controller.
    resample_s : float, optional
        Run on a uniform grid of this step instead of the log's own time base (for logs sampled
        much finer than the dynamics, or irregularly); the results are interpolated back.

    Returns
    -------
    (SimResult, dict)
        The run, and for each logged signal (by its log name) the simulated values, one per
        log sample.
    """
    document = as_document(spec)
    if "soc" in log.signals:
        document = copy.deepcopy(document)
        document.setdefault("battery", {})["initial_soc"] = float(log.signals["soc"][0])
    if resample_s is None:
        cycle = log.cycle()
    else:
        if not resample_s > 0:
            raise SimcoreInputError(f"resample_s: must be > 0 (got {resample_s!r})")
        t = np.arange(log.time_s[0], log.time_s[-1], resample_s)
        if log.time_s[-1] - t[-1] < 1e-9 * resample_s:
            t = t[:-1]
        t = np.append(t, log.time_s[-1])  # the grid ends where the log does
        cycle = Cycle(
            log.name,
            t,
            np.interp(t, log.time_s, log.speed_mps),
            np.interp(t, log.time_s, log.grade),
        )
    return _simulate_signals(document, cycle, list(log.signals), log.time_s, strategy, regen)


def _simulate_signals(
    document: dict,
    cycle: Cycle,
    names: list[str],
    time_s: np.ndarray,
    strategy: str | None,
    regen: bool | None,
) -> tuple[SimResult, dict[str, np.ndarray]]:
    parsed = parse_spec(document)
    vehicle = Vehicle(parsed)
    strategy = (strategy or parsed.controller["strategy"]).upper()
    regen = parsed.controller["regen"] if regen is None else regen
    try:
        make_strategy(strategy)
    except ValueError as exc:
        raise SimcoreInputError(str(exc)) from None
    resolved = {name: _resolve_signal(name, vehicle) for name in names}
    res = energy_cycle(vehicle, strategy, regen, cycle)["result"]
    return res, {name: _at_log_times(res, s, time_s) for name, s in resolved.items()}


def synthesise_log(
    spec: VehicleSpec | dict,
    cycle: Cycle,
    signals: tuple[str, ...] = ("battery_current_a", "battery_voltage_v"),
    noise: dict[str, float] | None = None,
    seed: int | None = None,
    strategy: str | None = None,
    regen: bool | None = None,
    name: str | None = None,
) -> LoggedDrive:
    """A logged drive made by the model itself, optionally with Gaussian noise added.

    For tests and demonstrations of validation and calibration: the run over ``cycle`` sampled
    exactly as :func:`run_on_log` samples a simulation, so a noise-free synthetic log
    reproduces itself. ``noise`` maps a signal to the standard deviation of the white noise
    added to it (in its unit); ``seed`` seeds the generator.
    """
    unknown = [s for s in signals if s not in LOG_SIGNALS]
    if unknown:
        raise SimcoreInputError(f"signals: unknown signal {unknown[0]!r}")
    _, simulated = _simulate_signals(
        as_document(spec), cycle, list(signals), cycle.time_s, strategy, regen
    )
    rng = np.random.default_rng(seed)
    for signal, sigma in (noise or {}).items():
        if signal not in simulated:
            raise SimcoreInputError(f"noise: {signal!r} is not among the signals")
        simulated[signal] = simulated[signal] + rng.normal(0.0, sigma, simulated[signal].size)
    return LoggedDrive(name or cycle.name, cycle.time_s, cycle.speed_mps, cycle.grade, simulated)


@dataclass
class SignalComparison:
    """One logged signal against its simulation: the overlay and its figures."""

    signal: str
    unit: str
    logged: np.ndarray = field(repr=False)
    simulated: np.ndarray = field(repr=False)
    nccp: float
    correlation_coefficient: float
    mean_error: float  # simulated - logged, mean (bias)
    rms_error: float
    max_abs_error: float

    def figures(self) -> dict:
        return {
            "unit": self.unit,
            "nccp": self.nccp,
            "correlation_coefficient": self.correlation_coefficient,
            "mean_error": self.mean_error,
            "rms_error": self.rms_error,
            "max_abs_error": self.max_abs_error,
        }


def compare_signal(signal: str, logged, simulated) -> SignalComparison:
    """NCCP, Pearson's r and the errors of one equally sampled signal pair."""
    x, y = np.asarray(logged, float), np.asarray(simulated, float)
    err = y - x
    return SignalComparison(
        signal=signal,
        unit=LOG_SIGNALS.get(signal, ""),
        logged=x,
        simulated=y,
        nccp=nccp(x, y),
        correlation_coefficient=correlation_coefficient(x, y),
        mean_error=float(np.mean(err)),
        rms_error=float(np.sqrt(np.mean(err**2))),
        max_abs_error=float(np.max(np.abs(err))),
    )


@dataclass
class ValidationResult:
    """A validation run: the per-signal comparisons, the overlays and the run's figures."""

    vehicle: str
    log: str
    strategy: str
    regen: bool
    time_s: np.ndarray = field(repr=False)
    signals: dict[str, SignalComparison]
    tracking: dict
    energy_kwh_per_100mi: float
    distance_mi: float
    wall_time_s: float
    result: SimResult | None = field(default=None, repr=False)

    @property
    def nccp_min(self) -> float:
        """The lowest NCCP over the logged signals (what a requirement "NCCP >= x" checks)."""
        return min(c.nccp for c in self.signals.values())

    @property
    def correlation_coefficient_min(self) -> float:
        values = [c.correlation_coefficient for c in self.signals.values()]
        finite = [v for v in values if np.isfinite(v)]
        return min(finite) if finite else float("nan")

    def figures(self) -> dict:
        """The named figures: the minima over signals, tracking, energy, and per signal."""
        return {
            "nccp_min": self.nccp_min,
            "correlation_coefficient_min": self.correlation_coefficient_min,
            **self.tracking,
            "energy_kwh_per_100mi": self.energy_kwh_per_100mi,
            "distance_mi": self.distance_mi,
            "wall_time_s": self.wall_time_s,
            "signals": {name: c.figures() for name, c in self.signals.items()},
        }

    def to_dict(self, overlays: bool = True) -> dict:
        """JSON-ready (NaN as None). ``overlays``: include the time series for plots."""
        out = {
            "vehicle": self.vehicle,
            "log": self.log,
            "strategy": self.strategy,
            "regen": self.regen,
            "n_samples": int(self.time_s.size),
            "duration_s": float(self.time_s[-1] - self.time_s[0]),
            "figures": self.figures(),
        }
        if overlays:
            out["overlays"] = {
                "time_s": self.time_s,
                "signals": {
                    name: {"unit": c.unit, "logged": c.logged, "simulated": c.simulated}
                    for name, c in self.signals.items()
                },
            }
        return json_safe(out)


def validate(
    spec: VehicleSpec | dict,
    log: LoggedDrive,
    strategy: str | None = None,
    regen: bool | None = None,
    resample_s: float | None = None,
    keep_result: bool = False,
) -> ValidationResult:
    """Run the architecture on a logged drive and compare every logged signal.

    Parameters
    ----------
    spec : VehicleSpec or dict
        The architecture.
    log : LoggedDrive
        From :func:`simcore.logdata.parse_log_csv`; it must log at least one signal.
    strategy, regen : optional
        Override the spec's controller.
    resample_s : float, optional
        See :func:`run_on_log`.
    keep_result : bool
        Keep the raw :class:`SimResult` on the result (not serialised).

    Returns
    -------
    ValidationResult
    """
    if not log.signals:
        raise SimcoreInputError(
            f"log {log.name!r} has no signal to compare (one of {', '.join(LOG_SIGNALS)})"
        )
    started = time.perf_counter()
    res, simulated = run_on_log(spec, log, strategy, regen, resample_s)
    comparisons = {
        name: compare_signal(name, log.signals[name], simulated[name]) for name in log.signals
    }
    # tracking on the log's own samples: the reference is the logged speed
    speed = np.interp(log.time_s, res.time_s, res.speed_mps)
    err_mph = (speed - log.speed_mps) * MPS_TO_MPH
    distance_mi = float(res.distance_m[-1]) / MILE_M
    battery_kwh = res.energies_j()["battery"] / J_PER_KWH
    return ValidationResult(
        vehicle=res.vehicle.name,
        log=log.name,
        strategy=res.strategy,
        regen=res.regen,
        time_s=log.time_s,
        signals=comparisons,
        tracking={
            "max_speed_error_mph": float(np.max(np.abs(err_mph))),
            "rms_speed_error_mph": float(np.sqrt(np.mean(err_mph**2))),
        },
        energy_kwh_per_100mi=100.0 * battery_kwh / distance_mi if distance_mi > 0 else float("nan"),
        distance_mi=distance_mi,
        wall_time_s=time.perf_counter() - started,
        result=res if keep_result else None,
    )
