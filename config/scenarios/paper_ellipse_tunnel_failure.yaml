# The paper scenario (paper_ellipse.yaml) with the bow tunnel thruster failing at
# t = 100 s: from then on the plant gives no force from it whatever the setpoints
# say, and the allocator is told at the same step (announce: true), so that its
# QPs are formed with the two main propellers alone. Paths are relative to this file.
name: paper_ellipse_tunnel_failure
description: Paper section 4 ellipse; the tunnel thruster fails (stuck at zero) at t = 100 s, announced
duration: 200.0          # s
dt: 0.01                 # s
mode: lockstep
initial_pose: [0.0, 0.0, 1.0471975511965976]
initial_velocity: [0.0, 0.0, 0.0]
disturbance: paper
reference:
  type: ellipse
  ellipse_semi_axes: [3.0, 2.0]
  ellipse_rate: 0.1
events:
  - {t: 100.0, thruster: tunnel, fault: stuck_zero, announce: true}
nodes:
  marine_sim:
    params_file: ../../src/marine_sim/config/marine_sim.yaml
  ship_controller:
    params_file: ../../src/ship_controller/config/ship_controller.yaml
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
