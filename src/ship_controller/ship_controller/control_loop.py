"""What the controller node does with its inputs, without ROS: the policy between messages and the law.

It owns the controller (law and reference), the RBF network, the pairing of
measurements with the allocator's statuses (``allocation_sync.py``) and the
node's live parameters. The node translates messages into the calls below
and publishes what they return:

* ``take_measurement`` refuses odometry whose stamp does not increase;
* ``take_status`` refuses a non-finite limit shortfall;
* ``step`` runs the controller and never gives a non-finite command (the
  law restarts from zero weights instead);
* ``apply`` takes a whole new config as one change: it rebuilds what the
  changed fields need (network, law, reference) and updates the rest in
  place, or refuses the config with the reason and changes nothing;
* ``request_mode``, ``take_pilot`` and ``take_axis_forces`` feed the modes
  (``modes.py``); the scripted pilot's events are applied at their sim times
  in ``step``, before the law runs, as the plant applies thruster events.

The pilot's clock is sim time (s): in lockstep the node stamps a pilot
message with the sim time of the last measurement, in real time with that
plus the wall time since it came, so the dead man runs on wall time there.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from marine_common.configs import changed_fields
from marine_common.finite import all_finite
from marine_common.notices import Notices, RejectedInputError
from marine_common.snapshot import (
    LoopSnapshot,
    SnapshotError,
    check_snapshot,
    restored,
    take_snapshot,
    with_leaves,
)
from marine_common.timed_events import EventSchedule
from ship_controller.allocation_sync import AllocationSync, Measurement
from ship_controller.config import ControllerConfig
from ship_controller.controller import (
    NETWORK_KEYS,
    REFERENCE_KEYS,
    ControllerStep,
    ShipController,
    build_law,
    build_network,
    build_reference,
    check_config,
    update_law,
)
from ship_controller.modes import MODES, AxisForces, PilotModes
from ship_controller.pilot_events import SCRIPT_STATION, parse_pilot_events
from ship_controller.pilot_input import twist_command


@dataclass
class LoopStep:
    step: ControllerStep
    shortfall: np.ndarray | None  # (3,) the allocator's limit shortfall used (N, N, Nm); None: not known
    reset: bool  # the law gave a non-finite command: it was reset and a zero command is sent


@dataclass
class ConfigChange:
    changed: set[str]  # the parameter names whose values changed
    notices: Notices = field(default_factory=Notices)  # what the change did that a log should say


class ControlLoop:
    SNAPSHOT_SKIP = ("config",)  # the parameters travel beside the state (docs/consequence.md)
    FINITE = (".network", ".controller")  # weights and the law's states: never restored non-finite

    def __init__(self, config: ControllerConfig) -> None:
        """From the node's config (raises ValueError with a reason)."""
        self.config = config
        self.network = build_network(config) if config.law == "rbfnn" else None
        self.modes = PilotModes(config)
        self.controller = ShipController(build_law(config, self.network), build_reference(config), self.modes)
        self.sync = AllocationSync(config.anti_windup)
        self.last_odom_ns: int | None = None
        self.script = EventSchedule(parse_pilot_events(config.pilot_events, MODES))
        self.script_notices = Notices()  # what the scripted pilot did at the last step, for the log
        self.pilot_refused = 0  # malformed or bursting commands and refused mode requests
        self.pilot_ignored = 0  # commands of a station not in command

    def request_mode(self, mode: str, station: str) -> str:
        """A mode for the next step, ``station`` taking command (``modes.PilotModes.request``): what
        the log says. ModeRequestError with the reason (counted in ``pilot_refused``)."""
        try:
            return self.modes.request(mode, station, self.last_odom_ns is not None)
        except ValueError:
            self.pilot_refused += 1
            raise

    def take_twist(self, linear: tuple, angular: tuple, t_s: float, arrival_s: float, station: str) -> str:
        """A Twist from ``station`` (REP 103, ``pilot_input.twist_command``), as :meth:`take_pilot`."""
        try:
            command = twist_command(linear, angular)
        except ValueError:
            self.pilot_refused += 1
            raise
        return self.take_pilot(command, t_s, arrival_s, station)

    def take_pilot(self, command: np.ndarray, t_s: float, arrival_s: float | None, station: str) -> str:
        """A pilot command (3,) body frame FRD from ``station`` at pilot time ``t_s`` (s): "used",
        "clamped" (a value past +/-1) or "ignored" (``station`` is not in command; counted).
        RejectedInputError for a malformed command or a burst (counted in ``pilot_refused``)."""
        if station != self.modes.station:
            self.pilot_ignored += 1
            return "ignored"
        try:
            return "clamped" if self.modes.pilot.take(command, t_s, arrival_s) else "used"
        except ValueError:
            self.pilot_refused += 1
            raise

    def take_axis_forces(self, largest: np.ndarray, smallest: np.ndarray) -> None:
        """The vessel's largest pure force per axis now (3,) each (N, N, Nm); RejectedInputError."""
        if not (all_finite(largest) and all_finite(smallest)) or np.any(largest < 0.0) or np.any(smallest > 0.0):
            raise RejectedInputError("axis forces must be finite, largest >= 0 and smallest <= 0")
        self.modes.axis_forces = AxisForces(np.array(largest, dtype=float), np.array(smallest, dtype=float))

    def _run_script(self, t_s: float) -> None:
        self.script_notices = Notices()
        for event in self.script.due(t_s):
            try:
                if event.switch_to:
                    self.script_notices.infos.append(self.request_mode(event.switch_to, SCRIPT_STATION))
                else:
                    self.take_pilot(np.array(event.command), t_s, None, SCRIPT_STATION)
            except ValueError as exc:  # ModeRequestError, RejectedInputError
                self.script_notices.warnings.append(f"pilot event '{event}' refused: {exc}")

    def apply(self, config: ControllerConfig) -> ConfigChange:
        """The new config as one change (ValueError with the reason: nothing changed)."""
        check_config(config)
        changed = changed_fields(self.config, config)
        notices = Notices()
        network = self.network if config.law == "rbfnn" else None
        if config.law == "rbfnn" and (network is None or changed.intersection(NETWORK_KEYS)):
            network = build_network(config)
            notices.infos.append(
                f"network rebuilt: n = {config.hidden_nodes}, sigma = {config.sigma}, seed = {config.seed}; "
                "weights reset to zero"
            )
        law = build_law(config, network) if changed.intersection(("law", *NETWORK_KEYS)) else self.controller.law
        reference = build_reference(config) if changed.intersection(REFERENCE_KEYS) else self.controller.reference
        if "pilot_events" in changed:
            self.script = EventSchedule(parse_pilot_events(config.pilot_events, MODES))
        update_law(law, config)
        self.modes.apply(config)
        self.network = network
        self.controller.replace_parts(law, reference)
        self.sync.needed = config.anti_windup
        self.config = config
        return ConfigChange(changed, notices)

    def take_measurement(self, stamp_ns: int, eta: np.ndarray, nu: np.ndarray) -> tuple[Measurement | None, bool]:
        """(the measurement to process now, or None while it waits for a status; a held one was
        superseded). Raises RejectedInputError for a stamp that does not increase."""
        if self.last_odom_ns is not None and stamp_ns <= self.last_odom_ns:
            last = self.last_odom_ns / 1e9
            raise RejectedInputError(f"time not increasing ({stamp_ns / 1e9:.3f} s after {last:.3f} s)")
        self.last_odom_ns = stamp_ns
        return self.sync.on_measurement(Measurement(stamp_ns, eta, nu))

    def take_status(self, stamp_ns: int, shortfall: np.ndarray) -> tuple[Measurement | None, bool]:
        """(a held measurement now ready, statuses are back after a timeout). Raises RejectedInputError for
        a non-finite shortfall."""
        if not all_finite(shortfall):
            raise RejectedInputError("non-finite limit_shortfall")
        return self.sync.on_status(stamp_ns, shortfall)

    def step(self, m: Measurement) -> LoopStep:
        """One controller step for ``m``; the command it gives is the one to publish."""
        shortfall = self.sync.shortfall()
        self._run_script(m.stamp_ns / 1e9)
        step = self.controller.step(m.stamp_ns / 1e9, m.eta, m.nu, shortfall)
        reset = not all_finite(step.output.tau)
        if reset:
            self.controller.law.reset()
            step.output.tau = np.zeros(3)
        self.sync.commanded(m.stamp_ns)
        return LoopStep(step, shortfall, reset)

    def snapshot(self, step_ns: int) -> LoopSnapshot:
        """The loop at the cut after step ``step_ns`` (docs/consequence.md): that step's command and
        its status taken, the next measurement not. One that came early (held for that status) is
        left out: the plant's state of the cut is that measurement."""
        if self.sync.last_command_ns != step_ns:
            raise SnapshotError(
                f"past the cut after t = {step_ns / 1e9:.3f} s (last command {self.sync.last_command_ns})"
            )
        snap = take_snapshot(self, "ship_controller", step_ns)
        if self.sync.pending is not None:
            snap = with_leaves(snap, {".sync.pending": None, ".last_odom_ns": self.sync.last_command_ns})
        return snap

    @classmethod
    def from_snapshot(cls, snapshot: LoopSnapshot) -> ControlLoop:
        """A new loop in the snapshot's state (SnapshotError with the reason: refused)."""
        check_snapshot(snapshot, "ship_controller", cls.FINITE)
        return restored(cls, ControllerConfig, snapshot)
