"""The lockstep handshake and the staleness watchdog without DDS (marine_sim.stepping)."""

from __future__ import annotations

from marine_sim.stepping import CommandFreshness, LockstepGate, Wait

DT = 10_000_000  # 10 ms in ns


def steps_taken(gate: LockstepGate, arrivals: list[int]) -> int:
    """Feed command stamps (ns) in arrival order as the node does; count the steps they advance."""
    t, in_force, steps = 0, None, 0
    gate.start()
    for stamp in arrivals:
        d = gate.on_command(stamp, t, in_force)
        if d.accept:
            in_force = stamp
        if d.advance:
            t += DT
            steps += 1
    return steps


def test_only_the_answer_stamped_with_the_step_advances_it():
    gate = LockstepGate(True, 0.0)
    gate.start()
    assert gate.on_command(0, 0, None).advance
    late = gate.on_command(0, DT, 0)  # a duplicate of the previous step's answer arrives in step 1
    assert late.accept and not late.advance
    assert gate.on_command(DT, DT, 0).advance


def test_one_late_duplicate_per_step_does_not_add_steps():
    # Each step's answer arrives twice (a late duplicate): 50 answers must give 50 steps, not 99
    # (a gate that matched "stamp <= now" would step on every duplicate).
    arrivals = [k * DT for k in range(50) for _ in range(2)]
    gate = LockstepGate(True, 0.0)
    assert steps_taken(gate, arrivals) == 50
    assert not gate.degraded


def test_ahead_stamps_are_rejected_and_reordered_ones_ignored():
    gate = LockstepGate(True, 0.0)
    gate.start()
    ahead = gate.on_command(2 * DT, DT, None)
    assert not ahead.accept and "ahead" in ahead.reject
    older = gate.on_command(0, DT, DT)
    assert not older.accept and older.ignored and older.reject is None


def test_a_missed_answer_degrades_until_answers_return():
    gate = LockstepGate(True, 0.0)
    gate.start()
    assert gate.wait is Wait.NORMAL
    assert gate.on_timeout() is True
    assert gate.wait is Wait.DEGRADED and gate.on_timeout() is False
    back = gate.on_command(DT, DT, None)
    assert back.advance and back.answers_back and gate.wait is Wait.NORMAL


def test_realtime_commands_never_advance_and_duration_finishes():
    gate = LockstepGate(False, 0.05)
    gate.start()
    d = gate.on_command(0, 0, None)
    assert d.accept and not d.advance
    assert not gate.after_step(0.04) and gate.after_step(0.05)
    assert not gate.on_command(0, 0, None).advance


def test_before_start_and_after_finish_nothing_advances():
    gate = LockstepGate(True, 0.02)
    assert not gate.on_command(0, 0, None).advance
    gate.start()
    assert gate.start() is False
    assert gate.after_step(0.02)
    assert not gate.on_command(2 * DT, 2 * DT, None).advance


def test_staleness_watchdog():
    w = CommandFreshness(0.5)
    assert w.check(0) == (True, False)  # no command yet: zero thrust, not a stale stretch
    assert w.accept(0) is False
    assert w.check(500_000_000) == (False, False)  # exactly the timeout: still fresh
    assert w.check(500_000_001) == (True, True)
    assert w.check(600_000_000) == (True, False)
    assert w.accept(600_000_000) is True
    assert w.check(600_000_000) == (False, False)
    w.reset()
    assert w.command_ns is None and not w.stale
