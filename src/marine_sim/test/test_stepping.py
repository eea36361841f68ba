"""The lockstep handshake and the staleness watchdog without DDS (marine_sim.stepping)."""

from __future__ import annotations

from marine_sim.stepping import MAX_CATCH_UP_STEPS, CommandFreshness, LockstepGate, RealTimePacer, Wait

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


def test_real_time_ticks_on_time_take_one_step_each():
    pacer = RealTimePacer(dt_s=0.01, factor=2.0)  # a step every 5 ms of wall time
    pacer.start(100.0, 0)
    steps = 0
    for k in range(1, 200):
        # ticks a little early or late around their period boundary: one step each
        n = pacer.due(100.0 + k * 0.005 + (0.001 if k % 2 else -0.001), steps)
        assert n == 1, k
        steps += n


def test_a_late_tick_catches_up_the_steps_it_missed():
    pacer = RealTimePacer(dt_s=0.01, factor=1.0)
    pacer.start(0.0, 0)
    assert pacer.due(0.01, 0) == 1
    assert pacer.due(0.0505, 1) == 4  # three periods skipped by the timer: steps 2-5 due now
    assert pacer.due(0.0505, 5) == 0  # nothing more due at the same moment
    assert pacer.due(0.06, 5) == 1  # and the pace goes on: 6 steps at 0.06 s


def test_a_long_stall_resets_the_pace_instead_of_a_burst():
    pacer = RealTimePacer(dt_s=0.01, factor=1.0)
    pacer.start(0.0, 0)
    stall = (MAX_CATCH_UP_STEPS + 10) * 0.01
    assert pacer.due(stall, 0) == 1
    assert pacer.due(stall + 0.01, 1) == 1  # the pace goes on from the stalled tick
    assert pacer.due(stall + 0.02, 2) == 1


def test_the_pace_starts_at_the_first_tick_when_not_started_and_follows_a_new_factor():
    pacer = RealTimePacer(dt_s=0.01, factor=1.0)
    assert pacer.due(5.0, 7) == 0  # the first tick starts the pace
    assert pacer.due(5.01, 7) == 1
    pacer.factor = 4.0
    pacer.start(5.01, 8)
    assert pacer.due(5.0125, 8) == 1  # 2.5 ms of wall time is one step at 4x
    assert pacer.due(5.02, 9) == 3


def test_time_starts_once():
    gate = LockstepGate(True, 0.0)
    assert gate.start() is True and gate.running
    assert gate.start() is False and gate.running


def test_a_refused_or_ignored_command_neither_applies_nor_advances():
    gate = LockstepGate(True, 0.0)
    gate.start()
    ahead = gate.on_command(2 * DT, DT, None)
    assert (ahead.accept, ahead.advance) == (False, False)
    assert ahead.reject == "stamp 0.020 s is ahead of sim time 0.010 s"
    older = gate.on_command(0, DT, DT)
    assert (older.accept, older.advance, older.ignored) == (False, False, True)


def test_only_an_answer_to_the_step_ends_a_degraded_stretch():
    gate = LockstepGate(True, 0.0)
    gate.start()
    gate.on_timeout()
    late = gate.on_command(0, DT, 0)  # accepted, but it answers an earlier step
    assert late.accept and not late.answers_back and gate.degraded
    answer = gate.on_command(DT, DT, 0)
    assert answer.answers_back and not gate.degraded
    assert not gate.on_command(2 * DT, 2 * DT, DT).answers_back  # back once, not again


def test_the_catch_up_limit_is_exactly_max_catch_up_steps_behind():
    pacer = RealTimePacer(0.01, 1.0)
    pacer.start(0.0, 0)
    assert pacer.due(MAX_CATCH_UP_STEPS * 0.01, 0) == MAX_CATCH_UP_STEPS  # at the limit: caught up
    pacer.start(0.0, 0)
    assert pacer.due((MAX_CATCH_UP_STEPS + 1) * 0.01, 0) == 1  # past it: one step, the pace restarts


def test_after_a_stall_the_pace_restarts_at_the_factor_in_force():
    # At 2x real time a step is 5 ms of wall time: the restart puts the pace one step (5 ms) back, so
    # 5 ms later one more step is due and 10 ms later two.
    pacer = RealTimePacer(0.01, 2.0)
    pacer.start(0.0, 0)
    assert pacer.due(10.0, 0) == 1
    assert pacer.due(10.005, 1) == 1
    assert pacer.due(10.010, 2) == 1 and pacer.due(10.010, 1) == 2


def test_pacer_counts_the_steps_taken_late():
    from marine_sim.stepping import RealTimePacer

    pacer = RealTimePacer(dt_s=0.01, factor=1.0)
    pacer.start(0.0, 0)
    done = 0
    for k in range(1, 11):  # ticks on time: one step each, none late
        assert pacer.due(k * 0.01, done) == 1
        pacer.taken(k * 0.01, done)
        done += 1
    assert pacer.late_steps == pacer.late_steps_one_period == 0
    # A tick 2 periods late: 3 steps due; the one taken now was due 2 periods ago.
    assert pacer.due(0.13, done) == 3
    pacer.taken(0.13, done)
    assert (pacer.late_steps, pacer.late_steps_one_period) == (0, 1)
    done += 1
    # The next one, taken as soon as its answer is in (0.133 s): due 1.3 periods ago, not counted.
    assert pacer.overdue(0.133, done)
    pacer.taken(0.133, done)
    done += 1
    assert (pacer.late_steps, pacer.late_steps_one_period) == (0, 1)
    # A step taken 5 periods after it was due counts both ways.
    pacer.taken(done * 0.01 + 0.06, done)
    assert (pacer.late_steps, pacer.late_steps_one_period) == (1, 2)


def test_a_step_is_overdue_only_once_its_time_has_passed():
    from marine_sim.stepping import RealTimePacer

    pacer = RealTimePacer(dt_s=0.01, factor=1.0)
    assert not pacer.overdue(0.0, 0)  # no pace yet
    pacer.start(0.0, 0)
    assert not pacer.overdue(0.009, 0) and pacer.due(0.009, 0) == 1  # a tick rounds, an answer does not
    assert pacer.overdue(0.0101, 0) and not pacer.overdue(0.0101, 1)
