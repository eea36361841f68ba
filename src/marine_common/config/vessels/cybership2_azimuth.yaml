# A Cybership II variant for thruster-configuration studies (not a real vessel):
# the starboard propeller with rudder replaced by an azimuth thruster of the
# same largest thrust (8 N) in every direction, one convex piece (a disk). Hull,
# damping, tunnel and port propeller as cybership2.yaml. Compared with the
# original and the six-thruster vessel by `scripts/capability.py --compare`.
# Angles in the paper's convention (0 deg astern, 90 starboard, 180 ahead, 270 port).
name: cybership2_azimuth
# Froude scale lambda (full-scale length / model length): Cybership II is a 1:70 model. Limits
# and environments given at full scale are scaled by it (lengths / lambda, speeds / sqrt(lambda)).
scale: 70.0

rigid_body:
  mass_matrix:
    - [25.8, 0.0, 0.0]
    - [0.0, 24.661, 1.095]
    - [0.0, 1.095, 2.76]
  damping:
    d11: [0.7225, 1.3274, 5.8664]
    d22: [0.8612, 36.2823, 8.05]
    d23: [-0.1079, 0.845, 3.45]
    d32: [-0.1052, -5.0437, -0.13]
    d33: [1.9, -0.08, 0.75]

thrusters:
  - name: tunnel
    type: fixed
    position: [1.14, 0.0]
    regions:
      - {mode: fixed, shape: segment, angle_deg: 90.0, t_min: -6.62, t_max: 6.76}
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 5.63}
  - name: main_port
    type: propeller_rudder
    position: [-0.54, -0.075]
    regions:
      - {mode: forward, shape: sector, angle_deg: 180.0, half_width_deg: 35.0, radius: 8.0, max_error: 0.05}
      - {mode: reverse, shape: segment, angle_deg: 0.0, t_min: 0.0, t_max: 5.5}
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 6.67, angle_rate_deg_per_s: 41.8}
  - name: azimuth_starboard
    type: rotatable
    position: [-0.54, 0.075]
    regions:
      - {mode: azimuth, shape: disk, radius: 8.0, max_error: 0.05}
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 6.67, angle_rate_deg_per_s: 41.8}
