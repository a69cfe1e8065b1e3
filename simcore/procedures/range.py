"""Range: UDDS and HWFET, combined 55/45 and adjusted by 0.7 (the EPA's label rule)."""

from __future__ import annotations

from .base import COMPOSITE, HIGHER, PROCEDURES, Figure, Procedure, public

COMBINED_UDDS_WEIGHT = 0.55
ADJUSTED_RANGE_FACTOR = 0.7


def range_test(udds: dict, hwfet: dict) -> dict:
    combined = (
        COMBINED_UDDS_WEIGHT * udds["range_mi"] + (1 - COMBINED_UDDS_WEIGHT) * hwfet["range_mi"]
    )
    return {
        "udds": public(udds),
        "hwfet": public(hwfet),
        "range_combined_mi": combined,
        "range_adjusted_mi": ADJUSTED_RANGE_FACTOR * combined,
    }


@PROCEDURES.register
class Range(Procedure):
    name = "range"
    label = "Range (UDDS + HWFET)"
    description = "UDDS and HWFET ranges, combined 55 % / 45 %, and adjusted (x 0.7)."
    kind = COMPOSITE
    order = 90
    parts = ("udds", "hwfet")
    figures = (
        Figure("range_combined_mi", "Combined range", "mi", 0, HIGHER, headline=True),
        Figure("range_adjusted_mi", "Adjusted range", "mi", 0, HIGHER, headline=True),
    )

    def combine(self, parts):
        return range_test(parts["udds"], parts["hwfet"])
