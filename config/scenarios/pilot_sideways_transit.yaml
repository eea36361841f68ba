# A pilot's exercise: a sideways transit of about 1 m to starboard in
# auto_heading, then auto_position where the ship stops, in the paper's
# Delta(t) (section 4.1). The ship keeps station at the origin for 40 s (the
# network learns the disturbance), then the scripted pilot takes the ship
# (ship_controller pilot_events.py): it pushes to starboard at a quarter of the
# largest pure sway force for 6.3 s, brakes for 2.6 s, lets go and hands over to
# auto_position, which holds the pose of that moment. Commands are body frame
# FRD [surge, sway, yaw], each a fraction of that axis's largest force.
# The allocator's slack weights are 100x the paper's so that the force asked on
# a pilot's axis is delivered (the paper's weights leave about 2 % of it as slack).
# The pilot moves the stick at half a deflection per second: with the thrusters'
# dynamics (actuators: vessel) the default 2 per second reverses the sway force
# faster than the thrusters turn, and the heading dips by 0.3 deg.
name: pilot_sideways_transit
description: Sideways transit of about 1 m in auto_heading, then auto_position, in the paper's Delta(t)
duration: 100.0          # s
dt: 0.01                 # s
mode: lockstep
initial_pose: [0.0, 0.0, 0.0]
initial_velocity: [0.0, 0.0, 0.0]
disturbance: paper
reference:
  type: station_keeping
  station_target: [0.0, 0.0, 0.0]
pilot:
  - {t: 40.0, mode: auto_heading}
  - {t: 40.0, command: [0.0, 0.25, 0.0]}
  - {t: 46.3, command: [0.0, -0.25, 0.0]}
  - {t: 48.9, command: [0.0, 0.0, 0.0]}
  - {t: 50.0, mode: auto_position}
nodes:
  ship_controller:
    overrides:
      pilot_ramp_per_s: 0.5
  thrust_allocator:
    overrides:
      solver: daqp
      q_diag: [10000.0, 10000.0, 100000.0]
