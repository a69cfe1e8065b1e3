"""How every page, export, chart and report writes a number, a figure, a spec key or a choice.

A figure's label, unit and decimals live where the figure is defined: the procedure's
``Figure`` in ``simcore.procedures`` (what a test reports). The few run figures that no
procedure owns (the wall time, the idle time of a unit) are defined here, in ``RUN_FIGURES``.
``figure_definition(test, key)`` finds either, and every writer formats through it:

- ``number(value, decimals)``: one number, grouped by thousands, never ``-0.000``, an em dash
  for none; without decimals, four significant digits and no exponent in the common range;
- ``exact(value)``: a value someone typed (a spec's, a sweep's), every digit it was given;
- ``signed(value, decimals)``: a difference, ``+1.2`` or ``-0.4`` (and ``0.0``, unsigned);
- ``quantity(value, unit, decimals)``: the number and its unit;
- ``figure_text(test, key, value)``: a figure as its definition writes it;
- ``figure_heading(test, key)``: "label (unit)", the header of a column or an axis;
- ``spec_label(key)`` / ``spec_path_label(path)``: a spec key or a dotted spec path in words
  with its unit ("Mass (kg)", "Body mass (kg)");
- ``choice_label``, ``test_label``: a stored name as its label (a strategy's:
  ``tradestudy.choices.strategy_label``).

Form fields are the one exception: ``input_number`` writes what a field holds, which must parse
back as the number it was (no grouping, no ×10ⁿ).
"""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

from simcore import procedures
from tradestudy.choices import RUN_TEST_CHOICES

DASH = "\u2014"

# Figures of a run that no procedure reports as its own.
RUN_FIGURES = {
    f.key: f
    for f in (
        procedures.Figure("wall_time_s", "wall time", "s", 3),
        procedures.Figure("unit_idle_s", "idle time", "s", 0),
    )
}

# Significant digits of a value written back as it was given (a spec's, a sweep's values):
# enough for any typed number, few enough to hide a float's binary noise (0.30000000000000004).
EXACT_DIGITS = 12

_SUPERSCRIPT = str.maketrans(
    "-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079"
)


def as_number(value: Any) -> float | None:
    """``value`` as a finite float, or None (booleans, text, NaN and infinities are none)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def _significant(value: float, digits: int) -> str:
    if value == 0:
        return "0"
    exponent = math.floor(math.log10(abs(value)))
    if -4 <= exponent < 9:
        decimals = max(digits - 1 - exponent, 0)
        text = f"{value:,.{decimals}f}"
        return text.rstrip("0").rstrip(".") if "." in text else text
    mantissa, power = f"{value:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa
    return f"{mantissa} \u00d7 10{str(int(power)).translate(_SUPERSCRIPT)}"


def number(
    value: Any, decimals: int | None = None, *, grouping: bool = True, digits: int = 4
) -> str:
    """One number for a reader: ``decimals`` fixed, or ``digits`` significant digits without
    them.

    Grouped by thousands (unless ``grouping`` is false), with no negative zero, and an em
    dash for a value that is not a finite number."""
    value = as_number(value)
    if value is None:
        return DASH
    text = _significant(value, digits) if decimals is None else f"{value:,.{int(decimals)}f}"
    if not grouping:
        text = text.replace(",", "")
    if text.startswith("-") and not any(c in "123456789" for c in text.split("\u00d7")[0]):
        text = text[1:]
    return text


def exact(value: Any, *, grouping: bool = True) -> str:
    """A value as it was given (``2681``, ``0.0085``, ``101,325``), not rounded for reading."""
    return number(value, grouping=grouping, digits=EXACT_DIGITS)


def signed(value: Any, decimals: int | None = None) -> str:
    """A difference with its sign: ``+1.22``, ``-0.4``; one that rounds to zero is unsigned."""
    text = number(value, decimals)
    if text == DASH or text.startswith("-") or not any(c in "123456789" for c in text):
        return text
    return f"+{text}"


def input_number(value: Any) -> str:
    """A number as a form field holds it: ``230`` for 230.0, else every digit of the float
    (``repr``), so that it parses back as the same number; no grouping and no ×10ⁿ, which
    a reader wants and a parser refuses."""
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return str(value)


def quantity(value: Any, unit: str = "", decimals: int | None = None) -> str:
    """The number and its unit ("1,234.5 kWh/100 mi"); an em dash alone for none."""
    text = number(value, decimals)
    if text == DASH or not unit:
        return text
    return f"{text} {unit}"


def yes_no(value: Any) -> str:
    """A setting that is on or off: "yes", "no", or an em dash when it is not set."""
    return DASH if value is None else ("yes" if value else "no")


def figure_definition(test: str, key: str) -> procedures.Figure:
    """The definition of ``key`` as ``test`` reports it: the procedure's own figure, a run
    figure, or a figure of that key elsewhere in the registry (a plain one as the last resort)."""
    proc = procedures.PROCEDURES.get(test)
    found = proc.figure(key) if proc is not None else None
    if test == procedures.CYCLE and found is None and key not in RUN_FIGURES:
        found = cycle_figure(key)
    return (
        found
        or RUN_FIGURES.get(key)
        or procedures.figure_of(key)
        or procedures.Figure(key, key.replace("_", " "), "", 3)
    )


def cycle_figure(key: str) -> procedures.Figure | None:
    """``key`` as a run on a library cycle reports it: an energy test's figure without the
    test's name ("energy", "range", and the MPGe as "fuel economy")."""
    for proc in procedures.procedures(procedures.ENERGY):
        found = proc.figure(key)
        if found is not None:
            label = found.label.removeprefix(proc.label).strip() or "fuel economy"
            return dataclasses.replace(found, label=label)
    return None


def figure_text(test: str, key: str, value: Any) -> str:
    """A figure's value with its decimals and unit."""
    definition = figure_definition(test, key)
    return quantity(value, definition.unit, definition.decimals)


def heading(label: str, unit: str = "") -> str:
    """ "label (unit)": a column header or an axis title."""
    return f"{label} ({unit})" if unit else label


def capitalised(text: str) -> str:
    """``text`` with a capital first letter (the rest as it is: "RMS", "MPGe" stay)."""
    return text[:1].upper() + text[1:]


def figure_heading(test: str, key: str) -> str:
    definition = figure_definition(test, key)
    return heading(capitalised(definition.label), definition.unit)


def choice_label(choices, value: Any) -> str:
    """The label of ``value`` among Django ``choices`` (a TextChoices class or pairs), or the
    value itself when it is not one of them."""
    pairs = choices.choices if hasattr(choices, "choices") else choices
    return dict(pairs).get(value, "" if value is None else str(value))


def test_label(test: str) -> str:
    """A shipped test by its label ("IVM to 60 mph"); ``all`` and ``cycle`` in words."""
    return choice_label(RUN_TEST_CHOICES, test)


# ---------------------------------------------------------------------------------------------
# Spec keys and paths: the unit a key's name carries, its words, and a path's place

# How a spec key's unit suffix reads; the longest suffix that matches wins.
SPEC_UNITS = {
    "a": "A",
    "g": "g",
    "j_per_k": "J/K",
    "k": "K",
    "k_per_w": "K/W",
    "kg": "kg",
    "kg_m2": "kg·m²",
    "kpa": "kPa",
    "kw": "kW",
    "kwh": "kWh",
    "lbf": "lbf",
    "lbf_per_mph": "lbf/mph",
    "lbf_per_mph2": "lbf/mph²",
    "m": "m",
    "m2": "m²",
    "mps": "m/s",
    "mps2": "m/s²",
    "n_per_m": "N/m",
    "n_per_mps": "N/(m/s)",
    "nm": "N·m",
    "ohm": "Ω",
    "pa": "Pa",
    "rpm": "rpm",
    "s": "s",
    "v": "V",
    "w": "W",
}
# Abbreviations written as the domain writes them.
LABEL_WORDS = {
    "cg": "CG",
    "epa": "EPA",
    "fr": "FR",
    "ocv": "OCV",
    "po": "PO",
    "soc": "SoC",
    "torque_speed": "torque-speed",
}
# Keys whose words alone say too little.
SPEC_LABELS = {
    "strategy": "Torque-distribution strategy",
    "regen": "Regenerative braking",
    "fr_rear_share": "FR rear torque share",
    "po_lambda": "PO penalty weight (W per W)",
    "regen_soc_derate": "Regen derate by state of charge",
    "regen_speed_derate": "Regen derate by speed",
    "driver": "Driver speed controller",
    "grade": "Road grade (rise/run)",
}
_PATH_STEP = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)(?:\[([^\]]*)\])?")


def spec_key_parts(key: str) -> tuple[str, str]:
    """A spec key's words and the unit its name ends with: ``peak_power_kw`` -> ("Peak
    power", "kW"); a key of SPEC_LABELS keeps its whole label and no unit."""
    if key in SPEC_LABELS:
        return SPEC_LABELS[key], ""
    for compound, shown in LABEL_WORDS.items():
        if "_" in compound:
            key = re.sub(rf"(^|_){compound}(_|$)", rf"\g<1>{shown}\g<2>", key)
    words = key.split("_")
    unit = ""
    for start in range(1, len(words)):
        suffix = "_".join(words[start:])
        if suffix in SPEC_UNITS:
            unit, words = SPEC_UNITS[suffix], words[:start]
            break
    return capitalised(" ".join(LABEL_WORDS.get(word, word) for word in words)), unit


def spec_label(key: str) -> str:
    """A spec key as a label, its unit in brackets: ``Ambient temperature (K)``."""
    return heading(*spec_key_parts(key))


def spec_unit(key: str) -> str:
    """The unit a spec key's name carries ("" for a ratio, a share or a text)."""
    return spec_key_parts(key)[1]


def _in_sentence(label: str) -> str:
    """A label inside a phrase: "Mass (kg)" -> "mass (kg)"; "EPA A", "SoC", "Kc" stay."""
    first = label.split(" ", 1)[0]
    return label[:1].lower() + label[1:] if len(first) > 2 and first[1:].islower() else label


def spec_path_label(path: str) -> str:
    """A dotted spec path in words with its unit: ``body.mass_kg`` -> "Body mass (kg)",
    ``drive_units[rear].loss_model.kc`` -> "Rear unit loss model Kc"; the path itself when it
    is not one."""
    steps = _PATH_STEP.findall(path)
    if not steps or "".join(f".{k}[{i}]" if i else f".{k}" for k, i in steps)[1:] != path:
        return path
    words = []
    for position, (key, index) in enumerate(steps):
        if key == "drive_units":
            if index.isdigit():
                words.append(f"drive unit {int(index) + 1}")
            else:
                words.append(f"{index} unit" if index and index != "*" else "drive unit")
        elif position < len(steps) - 1:
            words.append(_in_sentence(spec_key_parts(key)[0]))
        else:
            words.append(_in_sentence(spec_label(key)))
    return capitalised(" ".join(words))


def spec_value(value: Any) -> str:
    """A value of a spec document for reading: yes/no, a number as given, a short list, an
    em dash for none."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return exact(value)
    if isinstance(value, list):
        shown = ", ".join(spec_value(v) for v in value[:8])
        return f"[{shown}{', ...' if len(value) > 8 else ''}] ({len(value)} values)"
    return DASH if value is None else str(value)


# ---------------------------------------------------------------------------------------------
# How a least-squares fit ended (scipy.optimize.least_squares's status and message), in words

FIT_ENDINGS = (
    ("`gtol`", "converged: the gradient fell below its tolerance"),
    ("Both `ftol` and `xtol`", "converged: the cost and the parameters both stopped changing"),
    ("`ftol`", "converged: the cost stopped falling (below its tolerance)"),
    ("`xtol`", "converged: the parameters stopped changing (below their tolerance)"),
    (
        "maximum number of function evaluations",
        "stopped at the simulation budget before converging: raise it to fit further",
    ),
    ("callback", "stopped before converging"),
    ("Improper input", "not fitted: the fit's inputs were refused"),
)


def fit_ending(message: str, success: bool | None = None) -> str:
    """What a calibration's least-squares fit ended with, in words; an unknown message as it
    is, said to be a convergence or not."""
    text = message or ""
    for marker, words in FIT_ENDINGS:
        if marker in text:
            return words
    if not text:
        return "" if success is None else ("converged" if success else "did not converge")
    prefix = "converged" if success else "did not converge" if success is not None else ""
    return f"{prefix}: {text}" if prefix else text
