"""Calibration: fit chosen spec parameters to logged drives or to measured cycle results.

The parameters are dotted paths of :data:`simcore.parameters.CALIBRATION_PARAMETERS` (road load,
mass, auxiliary load, battery resistance, drive-unit loss coefficients and gearbox terms, a unit
addressed by axle: ``drive_units[rear].loss_model.kc``). The targets are

- :class:`LogTarget`: a logged drive; the residuals are simulated minus logged values of the
  chosen signals at every log sample, the model run on the logged speed trace
  (:func:`simcore.validation.run_on_log`), each signal divided by its ``sigma`` (the standard
  deviation of its measurement noise, in its unit) or, without one, by its RMS value;
- :class:`CycleTarget`: a measured result of a test procedure (``{"test": "udds", "metric":
  "energy_kwh_per_100mi", "value": 23.1, "sigma": 0.2}``); the residual is simulated minus
  measured, divided by ``sigma`` or, without one, by the measured value (a relative error). It
  may name the ``strategy`` and ``regen`` of its run, and with ``relative_to`` (a strategy) its
  value is a saving in percent: ``100 (1 - metric / metric of relative_to)``, both on the same
  test and regen setting (the strategy comparisons a source reports);
- :class:`PriorTarget`: what is known of a parameter before the fit (``{"parameter": path,
  "value": v, "sigma": s}``), the residual (x - v) / s. With priors a fit may have more
  parameters than measured results: it is then the maximum a-posteriori estimate with Gaussian
  priors, and the reported sigmas are the posterior ones.

The fit is :func:`scipy.optimize.least_squares` with bounds (method ``trf``) on the parameters
divided by their starting values, so that all are of order one whatever their unit (``x_scale``
1 in those variables); the Jacobian is by forward differences.

Uncertainty (1 sigma) comes from the Jacobian J of the normalised residuals at the solution. When
every target gives its sigmas the residuals are in units of their noise and cov = (J^T J)^-1;
otherwise the noise level is estimated from the fit itself, cov = s^2 (J^T J)^-1 with
s^2 = SSR / (n - p). Both assume independent residuals and a model that is linear in the
parameters over their uncertainty; a parameter held at a bound has no meaningful sigma (it is
reported, flagged in ``at_bound``).

:func:`calibrate` never modifies its input: the result carries a new document (a deep copy with
the fitted values and a ``notes.calibrations`` entry recording what was fitted, against what,
with what uncertainty, and when).
"""

from __future__ import annotations

import copy
import datetime as dt
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from .errors import SimcoreInputError, SpecError
from .logdata import LOG_SIGNALS, LoggedDrive
from .parameters import CALIBRATION_PARAMETERS, get_value, resolve, with_values
from .procedures import ALL, TESTS, run_test
from .reporting import json_safe
from .spec import VehicleSpec, parse_spec
from .strategies import STRATEGIES
from .validation import as_document, run_on_log

DEFAULT_DIFF_STEP = 1e-5  # relative step of the forward differences (the model is smooth)
DEFAULT_MAX_NFEV = 60


@dataclass(frozen=True)
class LogTarget:
    """Fit to a logged drive: the chosen ``signals`` (default: every logged one).

    ``sigma`` maps a signal to its measurement noise (its unit); a signal without one is
    normalised by its RMS value.
    """

    log: LoggedDrive
    signals: tuple[str, ...] | None = None
    sigma: dict[str, float] | None = None

    def chosen(self) -> tuple[str, ...]:
        signals = tuple(self.signals) if self.signals is not None else tuple(self.log.signals)
        for s in signals:
            if s not in self.log.signals:
                raise SimcoreInputError(f"targets: signal {s!r} is not in log {self.log.name!r}")
        if not signals:
            raise SimcoreInputError(f"targets: log {self.log.name!r} has no signal to fit")
        return signals

    @property
    def has_sigma(self) -> bool:
        return all(s in (self.sigma or {}) for s in self.chosen())

    def describe(self) -> dict:
        return {
            "log": self.log.name,
            "signals": list(self.chosen()),
            "sigma": dict(self.sigma or {}),
            "n_samples": int(self.log.time_s.size),
        }


@dataclass(frozen=True)
class CycleTarget:
    """Fit to a measured result: ``metric`` (a key of the command line's JSON) of ``test``,
    run with ``strategy`` and ``regen`` (the calibration's, else the spec's, when absent); with
    ``relative_to``, ``value`` is the saving over that strategy in percent."""

    test: str
    metric: str
    value: float
    sigma: float | None = None
    strategy: str | None = None
    regen: bool | None = None
    relative_to: str | None = None

    @property
    def has_sigma(self) -> bool:
        return self.sigma is not None

    def describe(self) -> dict:
        out = {"test": self.test, "metric": self.metric, "value": self.value, "sigma": self.sigma}
        for key in ("strategy", "regen", "relative_to"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        return out


@dataclass(frozen=True)
class PriorTarget:
    """What is known of ``parameter`` before the fit: ``value`` with standard deviation
    ``sigma``, in the parameter's unit."""

    parameter: str
    value: float
    sigma: float

    @property
    def has_sigma(self) -> bool:
        return True

    def describe(self) -> dict:
        return {"parameter": self.parameter, "value": self.value, "sigma": self.sigma}


def parse_target(target: Any) -> LogTarget | CycleTarget:
    """A target object from itself or from a dict.

    ``{"log": LoggedDrive, "signals": [...], "sigma": {...}}`` or ``{"test": "udds", "metric":
    "energy_kwh_per_100mi", "value": 23.1, "sigma": 0.2}`` (``sigma`` optional in both).
    """
    if isinstance(target, (LogTarget, CycleTarget, PriorTarget)):
        return target
    if not isinstance(target, dict):
        raise SimcoreInputError(f"targets: {target!r} is not a target")
    if "parameter" in target:
        unknown = set(target) - {"parameter", "value", "sigma"}
        if unknown:
            raise SimcoreInputError(f"targets: unknown key {sorted(unknown)[0]!r}")
        for key in ("value", "sigma"):
            if not isinstance(target.get(key), (int, float)) or isinstance(target[key], bool):
                raise SimcoreInputError(f"targets: a prior needs a number {key!r}")
        if not target["sigma"] > 0:
            raise SimcoreInputError(f"targets: sigma must be > 0 (got {target['sigma']!r})")
        return PriorTarget(str(target["parameter"]), float(target["value"]), target["sigma"])
    if "log" in target:
        unknown = set(target) - {"log", "signals", "sigma"}
        if unknown:
            raise SimcoreInputError(f"targets: unknown key {sorted(unknown)[0]!r}")
        if not isinstance(target["log"], LoggedDrive):
            raise SimcoreInputError("targets: 'log' must be a LoggedDrive (parse_log_csv)")
        signals = target.get("signals")
        return LogTarget(target["log"], tuple(signals) if signals else None, target.get("sigma"))
    unknown = set(target) - {"test", "metric", "value", "sigma", "strategy", "regen", "relative_to"}
    if unknown:
        raise SimcoreInputError(f"targets: unknown key {sorted(unknown)[0]!r}")
    for key in ("test", "metric", "value"):
        if key not in target:
            raise SimcoreInputError(f"targets: a cycle target needs {key!r}")
    if target["test"] not in TESTS or target["test"] == ALL:
        raise SimcoreInputError(f"targets: unknown test {target['test']!r}")
    sigma = target.get("sigma")
    if sigma is not None and not sigma > 0:
        raise SimcoreInputError(f"targets: sigma must be > 0 (got {sigma!r})")
    for key in ("strategy", "relative_to"):
        name = target.get(key)
        if name is not None and (not isinstance(name, str) or name.upper() not in STRATEGIES):
            raise SimcoreInputError(f"targets: {key} must be one of {', '.join(STRATEGIES)}")
    regen = target.get("regen")
    if regen is not None and not isinstance(regen, bool):
        raise SimcoreInputError("targets: regen must be true or false")
    return CycleTarget(
        target["test"],
        target["metric"],
        float(target["value"]),
        sigma,
        target.get("strategy") and target["strategy"].upper(),
        regen,
        target.get("relative_to") and target["relative_to"].upper(),
    )


def _check_sigmas(target: LogTarget) -> None:
    for s, sigma in (target.sigma or {}).items():
        if s not in LOG_SIGNALS:
            raise SimcoreInputError(f"targets: sigma for unknown signal {s!r}")
        if not sigma > 0:
            raise SimcoreInputError(f"targets: sigma of {s} must be > 0 (got {sigma!r})")


class _Model:
    """Residuals of every target for one set of parameter values; counts the simulations."""

    def __init__(self, document, paths, targets, strategy, regen):
        self.document = document
        self.paths = paths
        self.targets = targets
        self.strategy = strategy
        self.regen = regen
        self.simulations = 0
        self.evaluations = 0
        # normalisation of each log signal: its sigma, or its RMS (fixed, from the data)
        self.scales = []
        for t in targets:
            if isinstance(t, LogTarget):
                _check_sigmas(t)
                scales = {}
                for s in t.chosen():
                    if t.sigma and s in t.sigma:
                        scales[s] = float(t.sigma[s])
                    else:
                        rms = float(np.sqrt(np.mean(t.log.signals[s] ** 2)))
                        scales[s] = rms if rms > 0 else 1.0
                self.scales.append(scales)
            elif isinstance(t, PriorTarget):
                self.scales.append(t.sigma)
            else:
                self.scales.append(t.sigma if t.sigma is not None else abs(t.value) or 1.0)

    def document_at(self, x: np.ndarray) -> dict:
        return with_values(self.document, dict(zip(self.paths, x)), CALIBRATION_PARAMETERS)

    def evaluate(self, x: np.ndarray) -> list[dict]:
        """Per target: the normalised residuals and what was simulated."""
        self.evaluations += 1
        doc = self.document_at(x)
        try:
            parse_spec(doc)
        except SpecError as exc:
            raise SimcoreInputError(f"calibration left the schema's bounds: {exc}") from None
        out = []
        runs: dict = {}  # one simulation per (test, strategy, regen) per evaluation

        def figures_of(test, strategy, regen):
            key = (test, strategy or self.strategy, self.regen if regen is None else regen)
            if key not in runs:
                runs[key] = run_test(parse_spec(doc), *key)
                self.simulations += 2 if test == "range" else 1
            return runs[key]

        for t, scale in zip(self.targets, self.scales):
            if isinstance(t, PriorTarget):
                value = float(x[self.paths.index(t.parameter)])
                out.append({"simulated": value, "residuals": np.array([(value - t.value) / scale])})
            elif isinstance(t, LogTarget):
                _, sim = run_on_log(doc, t.log, self.strategy, self.regen)
                self.simulations += 1
                per = {}
                for s in t.chosen():
                    err = sim[s] - t.log.signals[s]
                    per[s] = {
                        "residuals": err / scale[s],
                        "rms_error": float(np.sqrt(np.mean(err**2))),
                    }
                out.append(
                    {
                        "signals": per,
                        "residuals": np.concatenate([p["residuals"] for p in per.values()]),
                    }
                )
            else:
                figures = figures_of(t.test, t.strategy, t.regen)
                if t.metric not in figures:
                    raise SimcoreInputError(
                        f"targets: test {t.test!r} reports no {t.metric!r} "
                        f"(it reports {', '.join(k for k in figures if k not in ('test',))})"
                    )
                value = float(figures[t.metric])
                if t.relative_to is not None:
                    reference = float(figures_of(t.test, t.relative_to, t.regen)[t.metric])
                    value = 100.0 * (1.0 - value / reference)
                out.append({"simulated": value, "residuals": np.array([(value - t.value) / scale])})
        return out

    def residuals(self, x: np.ndarray) -> np.ndarray:
        return np.concatenate([e["residuals"] for e in self.evaluate(x)])


def _label(target) -> str:
    if isinstance(target, LogTarget):
        return f"log {target.log.name}"
    if isinstance(target, PriorTarget):
        return f"prior {target.parameter}"
    label = f"{target.test} {target.metric}"
    if target.strategy:
        label += f" {target.strategy}"
    if target.regen is not None:
        label += " regen on" if target.regen else " regen off"
    if target.relative_to:
        label += f" saving over {target.relative_to} (%)"
    return label


def _target_report(target, before: dict, after: dict) -> dict:
    rms = lambda r: float(np.sqrt(np.mean(r**2)))  # noqa: E731
    out = {
        "target": _label(target),
        **target.describe(),
        "rms_normalised_before": rms(before["residuals"]),
        "rms_normalised_after": rms(after["residuals"]),
    }
    if isinstance(target, LogTarget):
        out["signals"] = {
            s: {
                "rms_error_before": before["signals"][s]["rms_error"],
                "rms_error_after": after["signals"][s]["rms_error"],
            }
            for s in target.chosen()
        }
    else:
        out["simulated_before"] = before["simulated"]
        out["simulated_after"] = after["simulated"]
    return out


@dataclass
class CalibrationResult:
    """A fit: fitted values, their 1-sigma uncertainty and correlation, the fit before/after."""

    parameters: list[str]
    initial: dict[str, float]
    fitted: dict[str, float]
    sigma: dict[str, float]
    covariance: np.ndarray = field(repr=False)
    correlation: np.ndarray = field(repr=False)
    at_bound: dict[str, bool]
    absolute_sigma: bool
    residual_variance: float  # s^2 = SSR / (n - p) of the normalised residuals
    cost_before: float  # 1/2 sum of squared normalised residuals
    cost_after: float
    n_residuals: int
    n_simulations: int
    success: bool
    message: str
    targets: list[dict] = field(repr=False)
    document: dict = field(repr=False)
    wall_time_s: float = 0.0

    def to_dict(self, include_document: bool = True) -> dict:
        """JSON-ready (NaN as None); the correlation matrix as rows in ``parameters`` order."""
        out = {
            "parameters": self.parameters,
            "initial": self.initial,
            "fitted": self.fitted,
            "sigma": self.sigma,
            "covariance": self.covariance,
            "correlation": self.correlation,
            "at_bound": self.at_bound,
            "absolute_sigma": self.absolute_sigma,
            "residual_variance": self.residual_variance,
            "cost_before": self.cost_before,
            "cost_after": self.cost_after,
            "n_residuals": self.n_residuals,
            "n_simulations": self.n_simulations,
            "success": self.success,
            "message": self.message,
            "targets": self.targets,
            "wall_time_s": self.wall_time_s,
        }
        if include_document:
            out["document"] = self.document
        return json_safe(out)


def _default_bounds(path: str) -> tuple[float, float]:
    if path.endswith("epa_B_lbf_per_mph"):
        return (-np.inf, np.inf)
    if path.endswith("gearbox_efficiency"):
        return (1e-6, 1.0)
    if path.endswith("gearbox_loss_coefficient") or path.endswith("drag_coefficient"):
        return (0.0, 1.0)
    return (0.0, np.inf)


def _notes_with(document: dict, entry: dict) -> Any:
    notes = copy.deepcopy(document.get("notes"))
    if notes is None:
        notes = {}
    elif isinstance(notes, str):
        notes = {"description": notes}
    notes.setdefault("calibrations", []).append(entry)
    return notes


def calibrate(
    document: VehicleSpec | dict,
    parameters: list[str],
    targets: list,
    bounds: dict[str, tuple[float, float]] | None = None,
    x0: dict[str, float] | None = None,
    strategy: str | None = None,
    regen: bool | None = None,
    max_nfev: int = DEFAULT_MAX_NFEV,
    diff_step: float = DEFAULT_DIFF_STEP,
    date: dt.date | None = None,
    on_progress: Callable[[int], None] | None = None,
) -> CalibrationResult:
    """Fit ``parameters`` of ``document`` to ``targets`` with bounded least squares.

    Parameters
    ----------
    document : dict or VehicleSpec
        The vehicle-spec/1 document; never modified.
    parameters : list of str
        Dotted paths of :data:`simcore.parameters.CALIBRATION_PARAMETERS`; a bad path raises
        :class:`SimcoreInputError` naming it.
    targets : list
        :class:`LogTarget`, :class:`CycleTarget` or their dict forms (:func:`parse_target`).
    bounds : dict, optional
        Path -> (lower, upper); default (0, inf) but (0, 1) for the drag and gearbox terms,
        unbounded for the EPA B coefficient.
    x0 : dict, optional
        Path -> starting value; default the document's value.
    strategy, regen : optional
        Override the spec's controller for every simulation.
    max_nfev : int
        Most residual evaluations (each runs every target once) before the fit gives up.
    diff_step : float
        Relative step of the forward-difference Jacobian.
    date : datetime.date, optional
        Date recorded in the notes (default today).
    on_progress : callable, optional
        Called with a percentage (1-99, never decreasing, each value once) as the fit uses up
        its budget of ``max_nfev`` evaluations, each with its ``len(parameters)`` Jacobian
        evaluations. A fit that converges early jumps from its last value to done.

    Returns
    -------
    CalibrationResult
        ``document`` is the new, calibrated document.
    """
    started = time.perf_counter()
    document = as_document(document)
    parse_spec(document)  # a bad document fails here, naming its field
    if not parameters:
        raise SimcoreInputError("parameters: name at least one parameter to fit")
    paths = [resolve(p, document, CALIBRATION_PARAMETERS).path for p in parameters]
    if len(set(paths)) != len(paths):
        raise SimcoreInputError("parameters: a parameter is named twice")
    targets = [parse_target(t) for t in targets]
    if not targets:
        raise SimcoreInputError("targets: give at least one target")
    targets = [
        PriorTarget(resolve(t.parameter, document, CALIBRATION_PARAMETERS).path, t.value, t.sigma)
        if isinstance(t, PriorTarget)
        else t
        for t in targets
    ]
    for t in targets:
        if isinstance(t, PriorTarget) and t.parameter not in paths:
            raise SimcoreInputError(f"targets: a prior on {t.parameter!r}, which is not fitted")
    bounds = {
        resolve(k, document, CALIBRATION_PARAMETERS).path: v for k, v in (bounds or {}).items()
    }
    unknown = set(bounds) - set(paths)
    if unknown:
        raise SimcoreInputError(f"bounds: {sorted(unknown)[0]!r} is not a fitted parameter")
    start = {resolve(k, document, CALIBRATION_PARAMETERS).path: v for k, v in (x0 or {}).items()}
    x_start = np.array(
        [float(start.get(p, get_value(document, p, CALIBRATION_PARAMETERS))) for p in paths]
    )
    lo = np.array([bounds.get(p, _default_bounds(p))[0] for p in paths], float)
    hi = np.array([bounds.get(p, _default_bounds(p))[1] for p in paths], float)
    for p, a, b, x in zip(paths, lo, hi, x_start):
        if not a < b:
            raise SimcoreInputError(f"bounds: {p}: lower must be below upper")
        if not a <= x <= b:
            raise SimcoreInputError(f"x0: {p} = {x:g} lies outside its bounds [{a:g}, {b:g}]")
    # work in x / scale so that every variable is of order one (x_scale 1 there)
    scale = np.where(x_start != 0.0, np.abs(x_start), np.where(np.isfinite(hi - lo), hi - lo, 1.0))
    model = _Model(document, paths, targets, strategy, regen)
    z_start = np.clip(
        x_start / scale, np.nextafter(lo / scale, np.inf), np.nextafter(hi / scale, -np.inf)
    )
    before = model.evaluate(x_start)
    r_before = np.concatenate([e["residuals"] for e in before])
    n, p = r_before.size, len(paths)
    if n < p:
        raise SimcoreInputError(f"targets: {n} residuals cannot fit {p} parameters")

    budget = (len(paths) + 1) * max_nfev + 2  # + the report's before and after evaluations
    shown = [0]

    def residuals(z: np.ndarray) -> np.ndarray:
        out = model.residuals(z * scale)
        if on_progress is not None:
            percent = min(99, max(1, int(100 * model.evaluations / budget)))
            if percent > shown[0]:
                shown[0] = percent
                on_progress(percent)
        return out

    fit = least_squares(
        residuals,
        z_start,
        bounds=(lo / scale, hi / scale),
        method="trf",
        x_scale=1.0,
        diff_step=diff_step,
        max_nfev=max_nfev,
    )
    x_fit = fit.x * scale
    after = model.evaluate(x_fit)
    ssr = float(np.sum(fit.fun**2))
    absolute = all(t.has_sigma for t in targets)
    s2 = ssr / (n - p) if n > p else float("nan")
    jtj = fit.jac.T @ fit.jac
    cov_z = np.linalg.pinv(jtj)
    if not absolute:
        cov_z = cov_z * s2
    cov = cov_z * np.outer(scale, scale)
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    fitted = {q: float(v) for q, v in zip(paths, x_fit)}
    sigma = {q: float(v) for q, v in zip(paths, sd)}
    at_bound = {q: bool(a != 0) for q, a in zip(paths, fit.active_mask)}
    reports = [_target_report(t, b, a) for t, b, a in zip(targets, before, after)]
    cost_before, cost_after = 0.5 * float(np.sum(r_before**2)), 0.5 * ssr

    new_doc = model.document_at(x_fit)
    entry = {
        "date": (date or dt.date.today()).isoformat(),
        "method": "scipy.optimize.least_squares (trf, bounded), simcore.calibration",
        "parameters": {
            q: {"initial": float(x0_), "fitted": fitted[q], "sigma": sigma[q]}
            for q, x0_ in zip(paths, x_start)
        },
        "uncertainty": (
            "1 sigma, cov = (J^T J)^-1 with the targets' sigmas"
            if absolute
            else "1 sigma, cov = s^2 (J^T J)^-1, s^2 = SSR / (n - p)"
        ),
        "targets": [t.describe() for t in targets],
        "cost_before": cost_before,
        "cost_after": cost_after,
    }
    new_doc["notes"] = _notes_with(document, json_safe(entry))
    return CalibrationResult(
        parameters=paths,
        initial={q: float(v) for q, v in zip(paths, x_start)},
        fitted=fitted,
        sigma=sigma,
        covariance=cov,
        correlation=corr,
        at_bound=at_bound,
        absolute_sigma=absolute,
        residual_variance=s2,
        cost_before=cost_before,
        cost_after=cost_after,
        n_residuals=n,
        n_simulations=model.simulations,
        success=bool(fit.success),
        message=str(fit.message),
        targets=reports,
        document=new_doc,
        wall_time_s=time.perf_counter() - started,
    )
