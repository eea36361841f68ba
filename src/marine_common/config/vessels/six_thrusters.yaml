# A six-thruster variant of Cybership II for allocation studies (not a real
# vessel): the Cybership II hull and damping, with two bow tunnel thrusters,
# two azimuth thrusters amidships whose discs lose a forbidden sector (the
# thrust would wash the hull), and the two aft propellers with rudders.
# Each azimuth region is the disc of radius 3 N minus the 60 deg around the
# stern direction (0 deg), split into two convex pieces of 150 deg each; each
# propeller has its forward sector and reverse segment. 2^4 = 16 region
# combinations. Same file format as cybership2.yaml; angles in the paper's
# convention (0 deg astern, 90 starboard, 180 ahead, 270 port).
# Thruster dynamics (used when a run asks for them): cybership2.yaml's
# assumptions, each thruster from zero to its full thrust in 1.2 s (tunnels
# 4 N: 3.33 N/s; azimuths 3 N: 2.5 N/s; propellers 8 N: 6.67 N/s), a lag of
# 0.24 s, and 41.8 deg/s for the azimuths and the rudders.
name: six_thrusters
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

# A single failure that takes several thrusters: the two tunnels share one switchboard (an
# assumption of this made-up layout, for the consequence analysis: docs/consequence.md).
failure_groups:
  bow_switchboard: [tunnel_fore, tunnel_aft]

thrusters:
  - name: tunnel_fore
    type: fixed
    position: [1.14, 0.0]
    regions:
      - {mode: fixed, shape: segment, angle_deg: 90.0, t_min: -4.0, t_max: 4.0}
    dynamics: &tunnel {time_constant_s: 0.24, force_rate_n_per_s: 3.33}
  - name: tunnel_aft
    type: fixed
    position: [0.95, 0.0]
    regions:
      - {mode: fixed, shape: segment, angle_deg: 90.0, t_min: -4.0, t_max: 4.0}
    dynamics: *tunnel
  - name: azimuth_starboard
    type: rotatable
    position: [0.0, 0.12]
    regions: &azimuth_with_forbidden_sector
      - {mode: starboard_half, shape: sector, angle_deg: 105.0, half_width_deg: 75.0, radius: 3.0, max_error: 0.02}
      - {mode: port_half, shape: sector, angle_deg: 255.0, half_width_deg: 75.0, radius: 3.0, max_error: 0.02}
    dynamics: &azimuth {time_constant_s: 0.24, force_rate_n_per_s: 2.5, angle_rate_deg_per_s: 41.8}
  - name: azimuth_port
    type: rotatable
    position: [0.0, -0.12]
    regions: *azimuth_with_forbidden_sector
    dynamics: *azimuth
  - name: main_starboard
    type: propeller_rudder
    position: [-0.54, 0.075]
    regions: &propeller_with_rudder
      - {mode: forward, shape: sector, angle_deg: 180.0, half_width_deg: 35.0, radius: 8.0, max_error: 0.05}
      - {mode: reverse, shape: segment, angle_deg: 0.0, t_min: 0.0, t_max: 5.5}
    dynamics: &main_propeller {time_constant_s: 0.24, force_rate_n_per_s: 6.67, angle_rate_deg_per_s: 41.8}
  - name: main_port
    type: propeller_rudder
    position: [-0.54, -0.075]
    regions: *propeller_with_rudder
    dynamics: *main_propeller
