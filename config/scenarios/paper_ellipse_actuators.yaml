# The paper's ellipse (paper_ellipse.yaml) with the thrusters' rotation speed and response time,
# the constraints paper section 5 names as the next step: each thruster follows its setpoints by
# the dynamics of the vessel file (config/vessels/cybership2.yaml in marine_common: lag 0.24 s,
# zero to full thrust in 1.2 s, rudders 41.8 deg/s), in the plant and in the allocator alike. The
# allocator plans forces the thrusters can reach (thrust_allocator rate_limits: true), and a
# switching penalty keeps a shaft from reversing back and forth (a reversal takes the thrust
# through zero at the lag's pace). `--set thrust_allocator.rate_limits=false` gives the paper's QP
# against the same plant. Paths are relative to this file.
name: paper_ellipse_actuators
description: Paper section 4 ellipse with thruster lag, force and turn rates (paper section 5)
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
actuators: vessel        # the vessel file's thruster dynamics, for the plant and the allocator
nodes:
  marine_sim:
    params_file: ../../src/marine_sim/config/marine_sim.yaml
  ship_controller:
    params_file: ../../src/ship_controller/config/ship_controller.yaml
  thrust_allocator:
    params_file: ../../src/thrust_allocator/config/thrust_allocator.yaml
    overrides:
      switching_penalty: 1.0   # without it: 41 shaft reversals after t = 20 s, 7.7 mm RMS 100-200 s
