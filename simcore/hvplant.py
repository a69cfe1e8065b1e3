"""A simple model of the HV hardware the power-moding machine commands, with fault injection.

Scenarios and property tests need feedback that answers the PSC's commands the way the vehicle
would: contactors that close and open after a delay, a DC link that charges through the precharge
resistor, inverters that report ready once enabled on a charged DC link. :class:`HvPlant` is that
model, stepped once per tick after the PSC; its :meth:`HvPlant.feedback` is what the PSC reads on
the next tick (one tick of I/O latency, as on the vehicle).

Faults can be injected at any time (:attr:`HvPlant.faults`):

- ``battery_contactors`` / ``hv_bus_contactors``: ``none``, ``stuck_open`` (never closes, or drops
  open if closed), ``welded`` (reads closed whatever the command);
- ``precharge``: ``none``, ``open_circuit`` (the DC link never charges);
- ``inverter_front`` / ``inverter_rear``: ``none``, ``not_ready`` (never reports ready),
  ``stuck_ready`` (reports ready whatever the command).

The numbers (see :class:`HvPlantConfig`) are typical of a 350 V pack with about 1 mF of DC-link
capacitance behind a 50 ohm precharge resistor (time constant 50 ms, 95 % in 150 ms) and
automotive main contactors (closing about 30 ms, opening about 15 ms).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .powermode import PowerModeInputs, PowerModeOutputs

FAULT_CHOICES = {
    "battery_contactors": ("none", "stuck_open", "welded"),
    "hv_bus_contactors": ("none", "stuck_open", "welded"),
    "precharge": ("none", "open_circuit"),
    "inverter_front": ("none", "not_ready", "stuck_ready"),
    "inverter_rear": ("none", "not_ready", "stuck_ready"),
}


@dataclass(frozen=True)
class HvPlantConfig:
    """Delays and electrical values of the HV plant model."""

    battery_voltage_v: float = 350.0
    contactor_close_delay_s: float = 0.03
    contactor_open_delay_s: float = 0.015
    precharge_time_constant_s: float = 0.05
    dc_link_discharge_time_constant_s: float = 0.2
    inverter_ready_delay_s: float = 0.04
    inverter_off_delay_s: float = 0.01
    inverter_min_voltage_ratio: float = 0.9


@dataclass
class _Contactor:
    closed: bool = False
    pending_s: float = 0.0

    def step(self, command: bool, fault: str, close_s: float, open_s: float, dt_s: float):
        if fault == "welded":
            self.closed, self.pending_s = True, 0.0
            return
        if fault == "stuck_open":
            self.closed, self.pending_s = False, 0.0
            return
        if command == self.closed:
            self.pending_s = 0.0
            return
        self.pending_s += dt_s
        if self.pending_s + 1e-9 >= (close_s if command else open_s):
            self.closed, self.pending_s = command, 0.0


@dataclass
class _Inverter:
    ready: bool = False
    pending_s: float = 0.0

    def step(self, enabled: bool, powered: bool, fault: str, cfg: HvPlantConfig, dt_s: float):
        if fault in ("stuck_ready", "not_ready"):
            # A faulted inverter reports it in its next status frame, without delay.
            self.ready, self.pending_s = fault == "stuck_ready", 0.0
            return
        want = enabled and powered
        if want == self.ready:
            self.pending_s = 0.0
            return
        self.pending_s += dt_s
        delay = cfg.inverter_ready_delay_s if want else cfg.inverter_off_delay_s
        if self.pending_s + 1e-9 >= delay:
            self.ready, self.pending_s = want, 0.0


@dataclass
class HvPlant:
    """Battery and HV bus contactors, precharge circuit, DC link and both inverters."""

    config: HvPlantConfig = field(default_factory=HvPlantConfig)
    faults: dict = field(default_factory=lambda: dict.fromkeys(FAULT_CHOICES, "none"))
    dc_link_voltage_v: float = 0.0
    _battery: _Contactor = field(default_factory=_Contactor)
    _precharge: _Contactor = field(default_factory=_Contactor)
    _hv_bus: _Contactor = field(default_factory=_Contactor)
    _front: _Inverter = field(default_factory=_Inverter)
    _rear: _Inverter = field(default_factory=_Inverter)

    @property
    def battery_contactors_closed(self) -> bool:
        return self._battery.closed

    @property
    def hv_bus_contactors_closed(self) -> bool:
        return self._hv_bus.closed

    def feedback(self, **driver_inputs) -> PowerModeInputs:
        """The power-moding inputs this plant presents, plus the driver's (key, EDS, IMD...)."""
        return PowerModeInputs(
            battery_contactors_closed=self._battery.closed,
            hv_bus_contactors_closed=self._hv_bus.closed,
            battery_voltage_v=self.config.battery_voltage_v,
            dc_link_voltage_v=self.dc_link_voltage_v,
            inverter_front_ready=self._front.ready,
            inverter_rear_ready=self._rear.ready,
            **driver_inputs,
        )

    def step(self, commands: PowerModeOutputs, dt_s: float) -> None:
        """Move the hardware by ``dt_s`` seconds towards the PSC's ``commands``."""
        cfg, f = self.config, self.faults
        close_s, open_s = cfg.contactor_close_delay_s, cfg.contactor_open_delay_s
        self._battery.step(
            commands.battery_contactors, f["battery_contactors"], close_s, open_s, dt_s
        )
        self._precharge.step(commands.precharge_contactor, "none", close_s, open_s, dt_s)
        self._hv_bus.step(commands.hv_bus_contactors, f["hv_bus_contactors"], close_s, open_s, dt_s)
        v_bat = cfg.battery_voltage_v
        if self._battery.closed and self._hv_bus.closed:
            self.dc_link_voltage_v = v_bat
        elif self._battery.closed and self._precharge.closed and f["precharge"] == "none":
            rise = 1.0 - math.exp(-dt_s / cfg.precharge_time_constant_s)
            self.dc_link_voltage_v += (v_bat - self.dc_link_voltage_v) * rise
        else:
            self.dc_link_voltage_v *= math.exp(-dt_s / cfg.dc_link_discharge_time_constant_s)
        powered = self.dc_link_voltage_v >= cfg.inverter_min_voltage_ratio * v_bat
        self._front.step(commands.inverters_enabled, powered, f["inverter_front"], cfg, dt_s)
        self._rear.step(commands.inverters_enabled, powered, f["inverter_rear"], cfg, dt_s)
