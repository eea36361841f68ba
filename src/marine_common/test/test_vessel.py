import numpy as np
import pytest
import yaml

from marine_common.vessel import VesselError, default_vessel_path, load_vessel, parse_vessel


def test_cybership2_description():
    vessel = load_vessel(default_vessel_path())
    assert vessel.thruster_names == ("tunnel", "main_port", "main_starboard")
    # Paper Table 2 positions.
    np.testing.assert_allclose(vessel.positions_m, [[1.14, 0.0], [-0.54, -0.075], [-0.54, 0.075]])
    tunnel = vessel.thrusters[0].regions[0]
    assert (tunnel.planar, tunnel.axis_angle_deg, tunnel.t_min, tunnel.t_max) == (False, 90.0, -6.62, 6.76)
    assert [r.mode for r in vessel.thrusters[1].regions] == ["forward", "reverse"]
    # Section 4.1 mass matrix.
    np.testing.assert_allclose(vessel.rigid_body.mass_matrix, [[25.8, 0, 0], [0, 24.661, 1.095], [0, 1.095, 2.76]])


def _base():
    return yaml.safe_load(default_vessel_path().read_text())


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d["thrusters"][0].update(type="warp"), "type must be one of"),
        (lambda d: d["thrusters"][0].update(position=[1.0]), "expected 2 numbers"),
        (lambda d: d["thrusters"][0]["regions"][0].update(t_min=9.0), "not ordered"),
        (lambda d: d["thrusters"][1].update(regions=[{"mode": "f", "shape": "blob"}]), "unknown shape"),
        (lambda d: d["rigid_body"].update(mass_matrix=[[1, 2, 0], [0, 1, 0], [0, 0, 1]]), "not symmetric"),
        (lambda d: d["rigid_body"]["damping"].update(d11=[1.0, "x", 2.0]), "not a list of numbers"),
        (lambda d: d["thrusters"][2].update(name="tunnel"), "duplicate names"),
        (lambda d: d.update(thrusters=[]), "non-empty list"),
    ],
)
def test_bad_descriptions_are_refused_with_a_reason(edit, message):
    data = _base()
    edit(data)
    with pytest.raises(VesselError, match=message):
        parse_vessel(data)


def test_missing_file(tmp_path):
    with pytest.raises(VesselError, match="cannot read"):
        load_vessel(tmp_path / "nope.yaml")
    (tmp_path / "bad.yaml").write_text("thrusters: [")
    with pytest.raises(VesselError, match="not valid YAML"):
        load_vessel(tmp_path / "bad.yaml")


def test_thruster_dynamics_from_the_vessel_file():
    vessel = load_vessel(default_vessel_path())
    tunnel, port, starboard = (t.dynamics for t in vessel.thrusters)
    # Froude-scaled at 1:70 (the file's comment): 2 s and 10 s to full thrust, 5 deg/s of rudder.
    assert tunnel.time_constant_s == port.time_constant_s == pytest.approx(2.0 / 70**0.5, abs=0.005)
    assert port.force_rate_n_per_s == pytest.approx(8.0 / (10.0 / 70**0.5), rel=0.01)
    assert tunnel.force_rate_n_per_s == pytest.approx(6.76 / (10.0 / 70**0.5), rel=0.01)
    assert port.angle_rate_deg_per_s == pytest.approx(5.0 * 70**0.5, rel=0.01) and tunnel.angle_rate_deg_per_s == 0.0
    assert port == starboard and not port.min_mode_time_s
    assert [t.turnable for t in vessel.thrusters] == [False, True, True]
    data = yaml.safe_load(default_vessel_path().read_text())
    del data["thrusters"][0]["dynamics"]
    assert not parse_vessel(data).thrusters[0].dynamics.enabled  # none given: none


@pytest.mark.parametrize(
    "dynamics, message",
    [
        ({"time_constant_s": -0.1}, r"thrusters\[0\] \(tunnel\)\.dynamics: actuator dynamics: time_constant_s must"),
        ({"force_rate": 1.0}, r"unknown key\(s\) \['force_rate'\]"),
        ({"angle_rate_deg_per_s": True}, "angle_rate_deg_per_s must be finite and >= 0, got True"),
        ({"min_mode_time_s": float("nan")}, "min_mode_time_s must be finite"),
        ([0.2, 1.0], "expected a mapping"),
    ],
)
def test_bad_thruster_dynamics_are_refused(dynamics, message):
    data = yaml.safe_load(default_vessel_path().read_text())
    data["thrusters"][0]["dynamics"] = dynamics
    with pytest.raises(VesselError, match=message):
        parse_vessel(data)
