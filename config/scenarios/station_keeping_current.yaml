# Station keeping in an ocean current that turns slowly: the water flows at
# 0.05 m/s (mean; speed sigma 0.005 m/s) toward a direction that wanders about
# north (sigma 0.5 rad) with a 100 s correlation time, a seeded first-order
# Gauss-Markov process in the plant (marine_sim current.py). The paper's
# Delta(t) is off so that the current is the only environmental force; the
# controller is not told of it: its network estimate f_hat has to take it up.
# The ship starts on its station at rest. Paths are relative to this file.
name: station_keeping_current
description: Station keeping at the origin in a slowly turning 0.05 m/s current (Gauss-Markov, seed 1)
duration: 300.0          # s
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
nodes:
  marine_sim:
    params_file: ../../src/marine_sim/config/marine_sim.yaml
  ship_controller:
    params_file: ../../src/ship_controller/config/ship_controller.yaml
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
