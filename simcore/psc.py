"""The PSC functional logic put together: power moding, range select and the torque gate.

:func:`gate_torque` is the one place where the torque architecture meets the two state machines:
the axle torques the strategy asks for reach the drive units only while propulsion is active and
the range is D or R (PSC-ETRS-001, PSC-TQ-007). It is a pure function so the time-step engine can
call it between the distribution and the drive units without taking on any state.

:class:`PscLogic` steps :class:`~simcore.powermode.PowerModeMachine` and
:class:`~simcore.etrs.EtrsMachine` in that order on each tick (the range select sees this tick's
power mode, so a fault removes the direction command on the tick it is seen) and gates the
torque request with the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .etrs import DIRECTION, EtrsConfig, EtrsInputs, EtrsMachine, EtrsOutputs, Range
from .powermode import (
    DEFAULT_TICK_S,
    PowerMode,
    PowerModeConfig,
    PowerModeInputs,
    PowerModeMachine,
    PowerModeOutputs,
)


def gate_torque(
    requested_axle_torques_nm: tuple[float, float],
    power_mode: PowerMode | str,
    range_: Range | str,
) -> tuple[float, float]:
    """Axle torque commands (front, rear) allowed by the power mode and the range.

    Parameters
    ----------
    requested_axle_torques_nm : (float, float)
        Front and rear axle torque from the torque architecture, in the driver's frame: positive
        propels in the selected direction, negative is regenerative braking.
    power_mode : PowerMode or str
        The power-moding state of this tick.
    range_ : Range or str
        The granted range of this tick.

    Returns
    -------
    (float, float)
        The commands in the vehicle frame: the request in D, the request negated in R (reverse),
        zero in P and N and whenever propulsion is not active. A non-finite request commands zero
        on that axle: a corrupted request must never reach a drive unit.
    """
    direction = (
        DIRECTION[Range(range_)] if PowerMode(power_mode) is PowerMode.PROPULSION_ACTIVE else 0
    )
    front, rear = (float(t) for t in requested_axle_torques_nm)
    if direction == 0:
        return 0.0, 0.0
    return tuple(direction * t if math.isfinite(t) else 0.0 for t in (front, rear))


@dataclass(frozen=True)
class PscInputs:
    """One tick of PSC inputs: the power-moding inputs, the driver's requests and the speed."""

    power: PowerModeInputs = field(default_factory=PowerModeInputs)
    range_request: Range | str | None = None
    brake_pressed: bool = False
    vehicle_speed_mps: float = 0.0
    axle_torque_request_front_nm: float = 0.0
    axle_torque_request_rear_nm: float = 0.0


@dataclass(frozen=True)
class PscOutputs:
    """One tick of PSC outputs."""

    power: PowerModeOutputs
    etrs: EtrsOutputs
    axle_torque_cmd_front_nm: float
    axle_torque_cmd_rear_nm: float


@dataclass
class PscLogic:
    """Power moding, range select and the torque gate, stepped together once per tick."""

    power_config: PowerModeConfig = field(default_factory=PowerModeConfig)
    etrs_config: EtrsConfig = field(default_factory=EtrsConfig)
    power: PowerModeMachine = field(init=False)
    etrs: EtrsMachine = field(init=False)

    def __post_init__(self):
        self.power = PowerModeMachine(self.power_config)
        self.etrs = EtrsMachine(self.etrs_config)

    def step(self, inputs: PscInputs, dt_s: float = DEFAULT_TICK_S) -> PscOutputs:
        """Advance both machines by one tick and gate the torque request."""
        power = self.power.step(inputs.power, dt_s)
        etrs = self.etrs.step(
            EtrsInputs(
                inputs.range_request,
                power.propulsion_active,
                inputs.brake_pressed,
                inputs.vehicle_speed_mps,
            )
        )
        front, rear = gate_torque(
            (inputs.axle_torque_request_front_nm, inputs.axle_torque_request_rear_nm),
            power.state,
            etrs.range,
        )
        return PscOutputs(power, etrs, front, rear)
