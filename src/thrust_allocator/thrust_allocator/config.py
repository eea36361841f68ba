"""thrust_allocator's configuration: every parameter with its default, written once.

Each field is a ``param``: its default and its description. The node
declares its ROS parameters from them, ``config/thrust_allocator.yaml`` is
written from them (``scripts/write_parameter_files.py``; a test checks it),
the allocator's parts take their defaults from here, and
``allocator.build_allocator`` makes the allocator from a config in the node
and in the compute-only loop alike.
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import PAPER_STEP_S, param
from marine_common.publisher_census import ForeignPublisherConfig


@dataclass(frozen=True)
class AllocatorConfig(ForeignPublisherConfig):
    """thrust_allocator parameters: paper section 4.2 defaults."""

    vessel_file: str = param("", "Vessel description YAML; empty: marine_common's Cybership II")
    solver: str = param("osqp", "osqp, daqp or pinv (unconstrained baseline)")
    p_diag: tuple[float, ...] = param(
        (1.0,),
        "P diagonal, eq. (38): one value p (P = p I, sized from the vessel: the paper's P = I6 on Cybership "
        "II) or one per force component (2h)",
    )
    q_diag: tuple[float, float, float] = param((100.0, 100.0, 1000.0), "Q diagonal, eq. (38): slack weights [X, Y, N]")
    beta: float = param(1.0, "beta, eq. (38): weight of the largest force")
    switching_penalty: float = param(0.0, "Cost added to a combination other than the previous one")
    # Measured (scripts/bench_allocation.py): bounded solves 1.01 QPs per step on the smooth sequence, on
    # Cybership II and on the 16-combination vessel alike.
    search: str = param(
        "bounded",
        "Combination search: bounded (enumeration pruned by dual bounds, usually one QP), enumerate (one QP "
        "per combination, the paper) or branch_and_bound (convex-hull relaxation); all give the same optimum",
    )
    osqp_eps_abs: float = param(1e-4, "OSQP absolute tolerance")
    osqp_eps_rel: float = param(1e-4, "OSQP relative tolerance")
    osqp_max_iter: int = param(4000, "OSQP iteration cap")
    osqp_polishing: bool = param(True, "OSQP solution polishing")
    # Fault detection: supervision/fault_detection.py
    fault_detection: bool = param(
        False,
        "Take out, without being told, a thruster whose delivered force (from /applied_wrench) differs from "
        "its command by more than fault_detection_threshold on fault_detection_steps steps in a row. The "
        "command is compared with what the allocator predicts the thruster gives (actuator_dynamics)",
    )
    fault_detection_threshold: float = param(0.05, "Pair error (N) that counts as not delivered")
    fault_detection_steps: int = param(10, "Consecutive steps that declare a fault")
    # The delivery check, an alarm on /diagnostics: supervision/delivery.py
    delivery_gap_threshold: float = param(
        0.05,
        "Largest component (N, Nm) of |applied - planned| wrench above which a step counts as not delivered",
    )
    delivery_gap_time_constants: float = param(
        3.0,
        "How many of the slowest thruster's time constants a gap may last before it is an alarm",
    )
    # 0.1 s at the paper's step: a detected fault (10 steps) is out by then
    delivery_gap_min_steps: int = param(10, "Steps a gap may always last before it is an alarm")
    clock_wait: float = param(
        0.1,
        "Wall seconds a /tau that arrived before its step's /clock (possible across hosts) waits for that tick "
        "before it is answered at the current sim time",
    )
    thruster_events: str = param(
        "",
        "Announced thruster states 'T THRUSTER failed|derated FACTOR|ok' separated by ';', taken when sim time "
        "reaches T (a past T: at the next /tau); the next QPs are formed without a failed thruster and with a "
        "derated one's region scaled. Setting it replaces the pending events",
    )
    actuator_dynamics: bool = param(
        False,
        "The thrusters follow their setpoints by the vessel file's dynamics (as the plant's "
        "actuator_dynamics): their actual forces are predicted",
    )
    rate_limits: bool = param(
        True,
        "With actuator_dynamics: each step, plan forces the thrusters can reach from their actual ones (lag, "
        "force and turn rates); false: the paper's QP",
    )
    dt: float = param(PAPER_STEP_S, "One allocation step (s): the plant's step")
    snapshot_period_s: float = param(
        0.0,
        "Sim seconds between snapshots of the loop on /snapshot/NODE for the consequence analysis "
        "(docs/consequence.md); 0: none",
    )
