"""Plant thruster faults: applied physically, whatever the command says; recovery."""

import numpy as np
import pytest

from marine_common.vessel import load_vessel_file
from marine_sim.actuators import ThrusterBank
from marine_sim.faults import FaultSchedule


def bank() -> ThrusterBank:
    return ThrusterBank(load_vessel_file(""))


def test_stuck_zero_stuck_at_reduced_and_recover():
    b = bank()
    command = np.array([[0.0, 1.5], [2.0, 0.0], [2.0, 0.0]])
    b.command(command)
    faults = FaultSchedule(b.vessel, "1 tunnel stuck_zero; 2 main_port stuck_at 1.0 0; 3 main_starboard reduced 0.125")
    assert faults.apply_due(b.set_fault, 0.5) == []
    np.testing.assert_array_equal(b.actual, command)
    assert [str(e) for e in faults.apply_due(b.set_fault, 1.0)] == ["1 tunnel stuck_zero"]
    np.testing.assert_array_equal(b.actual[0], [0.0, 0.0])  # at once, on the command in force
    b.command(command)  # a new command does not bring it back
    np.testing.assert_array_equal(b.actual[0], [0.0, 0.0])
    port, starboard = b.vessel.thruster_names.index("main_port"), b.vessel.thruster_names.index("main_starboard")
    faults.apply_due(b.set_fault, 2.0)
    # Angle 0 in the paper's convention points astern: 1 N along -x (FRD).
    np.testing.assert_allclose(b.actual[port], [-1.0, 0.0], atol=1e-15)
    faults.apply_due(b.set_fault, 3.0)
    # Forward thrust limit 8 N x 0.125 = 1 N: the 2 N command is clipped to 1 N (less the sector
    # polygon's stated inside error, scaled alike), along the same axis.
    forward = b.vessel.thrusters[starboard].regions[0]
    assert np.max(np.linalg.norm(forward.vertices, axis=1)) == pytest.approx(8.0)
    assert 1.0 - 0.125 * forward.approximation_error_n - 1e-12 <= b.actual[starboard][0] <= 1.0 + 1e-12
    assert b.actual[starboard][1] == pytest.approx(0.0, abs=1e-12)
    clipped = b.clipped_commands
    b.command(command)
    assert b.clipped_commands == clipped + 1
    tau = b.generalized_force()
    np.testing.assert_allclose(tau, b.configuration_matrix @ b.actual.reshape(-1))
    recover = FaultSchedule(b.vessel, "0 tunnel recover; 0 main_port recover; 0 main_starboard recover")
    recover.apply_due(b.set_fault, 3.0)
    b.command(command)
    np.testing.assert_array_equal(b.actual, command)


def test_bad_fault_events_are_refused_with_the_reason():
    vessel = load_vessel_file("")
    for text, why in [
        ("1 bow stuck_zero", "unknown thruster"),
        ("1 tunnel reduced 0", r"\(0, 1\]"),
        ("1 tunnel reduced 1.5", r"\(0, 1\]"),
        ("1 tunnel stuck_at 1", "2 argument"),
        ("1 tunnel melt", "one of"),
    ]:
        with pytest.raises(ValueError, match=why):
            FaultSchedule(vessel, text)
