# The paper scenario on the six-thruster variant of Cybership II
# (src/marine_common/config/vessels/six_thrusters.yaml: 16 region
# combinations): the controller is unchanged, only the vessel file differs,
# which the plant and the allocator both read.
name: six_thrusters_ellipse
description: The paper ellipse under Delta(t) with six thrusters (16 region combinations)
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
    overrides:
      search: branch_and_bound
vessel_file: ../../src/marine_common/config/vessels/six_thrusters.yaml
