# Saturation case: the paper scenario on an ellipse run 2.5 times as fast
# (0.25 rad/s, up to 0.75 m/s along the path) under the same Delta(t). The
# thrust limits bind through the transient and again whenever the path's
# acceleration and the disturbance add up. With the anti-windup on, the RBF-NN
# law keeps tracking to a few millimetres; with it off (and the force box
# off, which needs it), the law winds up and the ship loses the path
# (scripts/compare_anti_windup.py runs both through the graph).
name: fast_ellipse
description: Saturation case - the paper ellipse at 0.25 rad/s (2.5x) under Delta(t)
duration: 120.0          # s
dt: 0.01                 # s
mode: lockstep           # lockstep | realtime
initial_pose: [0.0, 0.0, 1.0471975511965976]
initial_velocity: [0.0, 0.0, 0.0]
disturbance: paper       # paper | none | [X, Y, N]
reference:
  type: ellipse
  ellipse_semi_axes: [3.0, 2.0]
  ellipse_rate: 0.25
actuators: none           # ideal thrusters: the paper has no actuator dynamics
nodes:
  marine_sim:
    params_file: ../../src/marine_sim/config/marine_sim.yaml
  ship_controller:
    params_file: ../../src/ship_controller/config/ship_controller.yaml
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
