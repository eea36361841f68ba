"""Which step a /tau answers when it overtakes its step's /clock (command_stamps.py)."""

from __future__ import annotations

from thrust_allocator.command_stamps import CommandStamps

MS = 1_000_000


def test_before_the_clock_ticks_every_command_is_answered_at_once():
    # No sim running (a user publishing /tau by hand): nothing waits.
    stamps = CommandStamps()
    assert [stamps.on_command(k, 0) for k in range(3)] == [0, 0, 0]
    assert stamps.held == 0


def test_a_command_ahead_of_its_tick_waits_for_it():
    stamps = CommandStamps()
    assert stamps.on_tick(0) is None
    assert stamps.on_command("c0", 0) == 0
    assert stamps.on_tick(10 * MS) is None  # nothing held
    assert stamps.on_command("c1", 10 * MS) == 10 * MS  # the usual order: tick, then command
    assert stamps.on_command("c2", 10 * MS) is None  # computed from the next step's /odom: its /clock is late
    assert stamps.on_tick(20 * MS) == ("c2", 20 * MS)
    assert stamps.on_command("c3", 30 * MS) == 30 * MS
    assert (stamps.held, stamps.superseded) == (1, 0)


def test_a_newer_command_supersedes_a_held_one():
    stamps = CommandStamps()
    stamps.on_tick(10 * MS)
    stamps.on_command("a", 10 * MS)
    assert stamps.on_command("b", 10 * MS) is None
    assert stamps.on_command("c", 10 * MS) is None
    assert stamps.on_tick(20 * MS) == ("c", 20 * MS)
    assert (stamps.held, stamps.superseded) == (2, 1)


def test_a_tick_that_does_not_come_releases_the_command_at_the_current_time():
    stamps = CommandStamps()
    stamps.on_tick(10 * MS)
    stamps.on_command("a", 10 * MS)
    assert stamps.on_command("b", 10 * MS) is None
    assert stamps.release(10 * MS) == ("b", 10 * MS)  # as an allocator without the wait would stamp it
    assert stamps.release(10 * MS) is None
    assert stamps.on_tick(20 * MS) is None


def test_after_the_sim_is_reset_to_zero_a_command_is_answered_at_once():
    # marine_sim's ~/reset sends the clock back to 0; the new run's first command must not wait
    # for the clock to pass the old run's last stamp.
    stamps = CommandStamps()
    stamps.on_tick(5000 * MS)
    assert stamps.on_command("old", 5000 * MS) == 5000 * MS
    assert stamps.on_command("new run", 0) == 0
    assert stamps.on_command("next", 10 * MS) == 10 * MS
    assert stamps.pending is None  # nothing waits


def test_a_command_released_after_the_clock_went_back_takes_the_current_time():
    stamps = CommandStamps()
    stamps.on_command("a", 5000 * MS)
    assert stamps.on_command("b", 5000 * MS) is None
    assert stamps.release(30 * MS) == ("b", 30 * MS)  # reset while it waited: the new run's time


def test_the_first_tick_is_waited_for_too():
    # The clock starts at t = 0; the 10 ms step's command can overtake the /clock of 10 ms while
    # the allocator's time still reads 0, as the answer of step 0 did. It waits for that tick.
    stamps = CommandStamps()
    assert stamps.on_tick(0) is None
    assert stamps.on_command("step 0", 0) == 0
    assert stamps.on_command("step 1", 0) is None
    assert stamps.on_tick(10 * MS) == ("step 1", 10 * MS)


def test_a_clock_that_goes_back_starts_a_new_run():
    stamps = CommandStamps()
    stamps.on_tick(5000 * MS)
    assert stamps.on_command("old", 5000 * MS) == 5000 * MS
    assert stamps.on_tick(0) is None  # ~/reset
    assert stamps.on_command("new run", 0) == 0
    assert stamps.on_command("its next step", 0) is None
    assert stamps.on_tick(10 * MS) == ("its next step", 10 * MS)
