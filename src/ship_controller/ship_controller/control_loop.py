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
  place, or refuses the config with the reason and changes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from marine_common.configs import changed_fields
from marine_common.finite import all_finite
from marine_common.notices import Notices, RejectedInputError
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
    def __init__(self, config: ControllerConfig) -> None:
        """From the node's config (raises ValueError with a reason)."""
        self.config = config
        self.network = build_network(config) if config.law == "rbfnn" else None
        self.controller = ShipController(build_law(config, self.network), build_reference(config))
        self.sync = AllocationSync(config.anti_windup)
        self.last_odom_ns: int | None = None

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
        update_law(law, config)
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
        step = self.controller.step(m.stamp_ns / 1e9, m.eta, m.nu, shortfall)
        reset = not all_finite(step.output.tau)
        if reset:
            self.controller.law.reset()
            step.output.tau = np.zeros(3)
        self.sync.commanded(m.stamp_ns)
        return LoopStep(step, shortfall, reset)
