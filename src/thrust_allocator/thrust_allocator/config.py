"""thrust_allocator's configuration: every parameter with its default, written once.

The node declares its ROS parameters from :class:`AllocatorConfig`'s
defaults (``config/thrust_allocator.yaml`` repeats them; a test checks that
they agree), the allocator's parts take their defaults from here, and
``allocator.build_allocator`` makes the allocator from a config in the node
and in the compute-only loop alike.
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import PAPER_STEP_S
from marine_common.publisher_census import ForeignPublisherConfig


@dataclass(frozen=True)
class AllocatorConfig(ForeignPublisherConfig):
    vessel_file: str = ""  # vessel description YAML; empty: marine_common's Cybership II
    solver: str = "osqp"  # osqp | daqp | pinv (unconstrained baseline)
    # P diagonal, eq. (38): one value p (P = p I, sized from the vessel: the paper's P = I6 on Cybership II)
    # or one per force component (2h)
    p_diag: tuple[float, ...] = (1.0,)
    q_diag: tuple[float, float, float] = (100.0, 100.0, 1000.0)  # Q diagonal, eq. (38): slack weights [X, Y, N]
    beta: float = 1.0  # beta, eq. (38): weight of the largest force
    switching_penalty: float = 0.0  # cost added to a combination other than the previous one (the paper: 0)
    # enumerate: one QP per combination (the paper); bounded: the same optimum, a combination solved only
    # where its dual bound could beat the previous step's (search.py); branch_and_bound: the convex-hull
    # relaxation. Measured (scripts/bench_allocation.py): bounded solves 1.01 QPs per step on the smooth
    # sequence, on Cybership II and on the 16-combination vessel alike.
    search: str = "bounded"
    osqp_eps_abs: float = 1e-4
    osqp_eps_rel: float = 1e-4
    osqp_max_iter: int = 4000
    osqp_polishing: bool = True
    # Detection (fault_detection.py): a thruster whose delivered force, seen in /applied_wrench,
    # differs from its command by more than the threshold on that many steps in a row is taken out.
    fault_detection: bool = False
    fault_detection_threshold: float = 0.05  # N, pair error
    fault_detection_steps: int = 10
    # The delivery check (delivery.py): a gap between the planned and the applied wrench above the
    # threshold (N, Nm) that lasts longer than that many of the slowest thruster's time constants,
    # and at least that many steps, is an alarm on /diagnostics: the plan is not delivered.
    delivery_gap_threshold: float = 0.05
    delivery_gap_time_constants: float = 3.0
    delivery_gap_min_steps: int = 10  # 0.1 s at the paper's step: a detected fault (10 steps) is out by then
    # Wall seconds a /tau that arrived before its step's /clock waits for that tick (command_stamps.py)
    # before it is answered at the current sim time.
    clock_wait: float = 0.1
    thruster_events: str = ""  # announced "T THRUSTER failed|derated FACTOR|ok; ..." (capacity.py); empty: none
    # true: the thrusters follow their setpoints by the vessel file's dynamics (the plant's
    # actuator_dynamics); the allocator predicts their actual forces (marine_common.actuator_model)
    actuator_dynamics: bool = False
    # with actuator_dynamics: plan, each step, forces the thrusters can reach from their actual forces
    # (reachable.py); false: the paper's QP, the dynamics only predicted
    rate_limits: bool = True
    dt: float = PAPER_STEP_S  # s, one allocation step (the plant's step, one /tau each)
