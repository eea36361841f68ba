# A pilot's exercise: DP station keeping in the current of
# station_keeping_current.yaml (0.05 m/s about north, Gauss-Markov, seed 1),
# with the port main propeller failing at t = 120 s (stuck at zero, announced
# to the allocator at once, as a drive's trip signal would).
# The ship keeps station at the origin under auto_track for 30 s, then the
# scripted pilot hands over to auto_position (DP) and holds there. The score
# sheet (limits: IMCA M 220's sample limits at 1:70, docs/pilot.md) says how
# long the ship stayed in green and what the failure did.
name: pilot_station_keeping_failure
description: DP station keeping in a 0.05 m/s current, the port main propeller failing at 120 s
duration: 240.0          # s
dt: 0.01                 # s
mode: lockstep
initial_pose: [0.0, 0.0, 0.0]
initial_velocity: [0.0, 0.0, 0.0]
disturbance: none
current:
  type: gauss_markov
  speed: 0.05            # m/s
  direction: 0.0         # rad toward which the water flows, from north clockwise
  speed_sigma: 0.005     # m/s
  direction_sigma: 0.5   # rad
  time_constant: 100.0   # s
  seed: 1
reference:
  type: station_keeping
  station_target: [0.0, 0.0, 0.0]
pilot:
  - {t: 30.0, mode: auto_position}
events:
  - {t: 120.0, thruster: main_port, fault: stuck_zero, announce: true}
nodes:
  thrust_allocator:
    overrides:
      solver: daqp
