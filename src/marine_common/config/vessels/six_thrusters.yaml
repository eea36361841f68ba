# A six-thruster variant of Cybership II for allocation studies (not a real
# vessel): the Cybership II hull and damping, with two bow tunnel thrusters,
# two azimuth thrusters amidships whose discs lose a forbidden sector (the
# thrust would wash the hull), and the two aft propellers with rudders.
# Each azimuth region is the disc of radius 3 N minus the 60 deg around the
# stern direction (0 deg), split into two convex pieces of 150 deg each; each
# propeller has its forward sector and reverse segment. 2^4 = 16 region
# combinations. Same file format as cybership2.yaml; angles in the paper's
# convention (0 deg astern, 90 starboard, 180 ahead, 270 port).
name: six_thrusters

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
  - name: tunnel_fore
    type: fixed
    position: [1.14, 0.0]
    regions:
      - {mode: fixed, shape: segment, angle_deg: 90.0, t_min: -4.0, t_max: 4.0}
  - name: tunnel_aft
    type: fixed
    position: [0.95, 0.0]
    regions:
      - {mode: fixed, shape: segment, angle_deg: 90.0, t_min: -4.0, t_max: 4.0}
  - name: azimuth_starboard
    type: rotatable
    position: [0.0, 0.12]
    regions: &azimuth_with_forbidden_sector
      - {mode: starboard_half, shape: sector, angle_deg: 105.0, half_width_deg: 75.0, radius: 3.0, max_error: 0.02}
      - {mode: port_half, shape: sector, angle_deg: 255.0, half_width_deg: 75.0, radius: 3.0, max_error: 0.02}
  - name: azimuth_port
    type: rotatable
    position: [0.0, -0.12]
    regions: *azimuth_with_forbidden_sector
  - name: main_starboard
    type: propeller_rudder
    position: [-0.54, 0.075]
    regions: &propeller_with_rudder
      - {mode: forward, shape: sector, angle_deg: 180.0, half_width_deg: 35.0, radius: 8.0, max_error: 0.05}
      - {mode: reverse, shape: segment, angle_deg: 0.0, t_min: 0.0, t_max: 5.5}
  - name: main_port
    type: propeller_rudder
    position: [-0.54, -0.075]
    regions: *propeller_with_rudder
