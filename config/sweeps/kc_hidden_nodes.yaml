# K_c (eq. (16)) against the number of hidden nodes n (Table 1: K_c = 15 I,
# n = 1000) on the paper ellipse: the 100-200 s RMS position error of each
# pair. Paths are relative to this file.
name: kc_hidden_nodes
scenario: ../scenarios/paper_ellipse.yaml
metric: windows.100-200.rms_position_error_m
grid:
  ship_controller.k_c: [[7.5, 7.5, 7.5], [15.0, 15.0, 15.0], [30.0, 30.0, 30.0]]
  ship_controller.hidden_nodes: [100, 300, 1000]
