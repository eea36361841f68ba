# The paper scenario (paper_ellipse.yaml) with the baseline controller: the
# body-frame nonlinear PID with conditional-integration anti-windup
# (ship_controller/pid.py) in place of the RBF-NN law, everything else the
# same (plant, disturbance, allocator, thrusters). Run both and compare the
# metrics.json windows; docs/results.md shows the two side by side.
name: paper_ellipse_pid
description: Baseline - the paper ellipse under Delta(t) with the nonlinear PID instead of the RBF-NN law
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
    overrides:
      law: pid
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
