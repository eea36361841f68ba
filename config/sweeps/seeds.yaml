# The paper run with 20 draws of the network's centers (ship_controller.seed):
# the spread of the 100-200 s RMS position error over seeds. Paths are
# relative to this file.
name: seeds
scenario: ../scenarios/paper_ellipse.yaml
metric: windows.100-200.rms_position_error_m
samples:
  count: 20
  seed: 2026
  params:
    ship_controller.seed: {integers: [0, 1000000]}
