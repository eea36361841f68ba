# As paper_ellipse_tunnel_failure.yaml, but the allocator is not told
# (announce: false): it has to notice from the plant's applied wrench that the
# tunnel does not deliver (fault_detection), then stops using it. Paths are
# relative to this file.
name: paper_ellipse_tunnel_failure_detected
description: Paper section 4 ellipse; the tunnel thruster fails (stuck at zero) at t = 100 s, detected, not announced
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
  - {t: 100.0, thruster: tunnel, fault: stuck_zero, announce: false}
nodes:
  marine_sim:
    params_file: ../../src/marine_sim/config/marine_sim.yaml
  ship_controller:
    params_file: ../../src/ship_controller/config/ship_controller.yaml
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
    overrides:
      fault_detection: true
