# Paper section 4: Cybership II tracks the ellipse x_d = 3 sin(0.1 t),
# y_d = 2 cos(0.1 t) with the heading along the tangent, from
# eta0 = [0, 0, pi/3] at rest, under the time-varying disturbance Delta(t),
# with the RBF-NN controller (Table 1 gains) and the QP allocator over the
# Cybership II thrusters (Table 2, Table 3, P = I6, Q = diag(100, 100, 1000),
# beta = 1) in the loop. Paths are relative to this file.
name: paper_ellipse
description: Paper section 4 - ellipse tracking under Delta(t) through the three-node graph
duration: 200.0          # s
dt: 0.01                 # s
mode: lockstep           # lockstep | realtime
initial_pose: [0.0, 0.0, 1.0471975511965976]
initial_velocity: [0.0, 0.0, 0.0]
disturbance: paper       # paper | none | [X, Y, N]
reference:
  type: ellipse
  ellipse_semi_axes: [3.0, 2.0]
  ellipse_rate: 0.1
actuators: none           # ideal thrusters: the paper has no actuator dynamics
nodes:
  marine_sim:
    params_file: ../../src/marine_sim/config/marine_sim.yaml
  ship_controller:
    params_file: ../../src/ship_controller/config/ship_controller.yaml
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
