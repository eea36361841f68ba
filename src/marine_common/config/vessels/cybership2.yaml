# Cybership II, a 1:70 model of a supply vessel (23.8 kg, 1.255 m).
# The one vessel description of the project: the plant (marine_sim) reads all
# of it, the thrust allocator reads `thrusters`. Units: SI (kg, m, N, s).
# Frames: body FRD (x forward, y starboard), positions relative to the CG.
name: cybership2

rigid_body:
  # Paper section 4.1. M in kg, kg m, kg m^2; C(nu) is built from M (the
  # section 4.1 C matrix is exactly that).
  mass_matrix:
    - [25.8, 0.0, 0.0]
    - [0.0, 24.661, 1.095]
    - [0.0, 1.095, 2.76]
  # D(nu) of section 4.1:
  #   d11 = c0 + c1 |u| + c2 u^2
  #   d22, d23, d32, d33 = c0 + c1 |v| + c2 |r|
  damping:
    d11: [0.7225, 1.3274, 5.8664]
    d22: [0.8612, 36.2823, 8.05]
    d23: [-0.1079, 0.845, 3.45]
    d32: [-0.1052, -5.0437, -0.13]
    d33: [1.9, -0.08, 0.75]

# Thrusters: paper Table 2 (positions) and section 4.2 (regions).
# Angles use the paper's convention: force direction measured from the stern
# (0 deg), counter-clockwise seen from above: 90 starboard, 180 ahead, 270 port.
# Region pieces are convex; a thruster's region is the union of its pieces.
# The allocator forms one QP per combination of pieces (paper Table 3).
thrusters:
  - name: tunnel            # No. 1, tunnel thruster in the bow
    type: fixed
    position: [1.14, 0.0]
    regions:
      # Fixed at 90 deg, sway force in [-6.62, 6.76] N (paper section 4.2).
      - {mode: fixed, shape: segment, angle_deg: 90.0, t_min: -6.62, t_max: 6.76}
# Numbering (Nos. 1-3 as in the paper's Table 2, Table 3 and Figs. 10-13): the
# paper's Table 2 puts No. 2 at L_y = +0.075 m and No. 3 at L_y = -0.075 m, but
# its L_y is positive to port, not starboard as in our FRD frame:
#  - its angles grow counter-clockwise seen from above, the positive sense of a
#    z-up frame, in which y (x forward) points to port;
#  - its Fig. 10 uses combinations 1 and 2 only, so by Table 3 No. 3 is the
#    propeller that goes astern, and Fig. 12 keeps No. 2 in forward mode
#    throughout; run on this model, it is the starboard propeller that goes
#    astern (combination usage in the README, "What it does").
# So No. 2 is the port propeller (FRD y = -0.075 m) and No. 3 the starboard one
# (FRD y = +0.075 m); read with a starboard-positive L_y, our runs would use
# combinations 1 and 3 instead, against Fig. 10.
  - name: main_port         # No. 2, propeller with rudder, port (paper L_y = +0.075, port-positive)
    type: propeller_rudder
    position: [-0.54, -0.075]
    regions: &propeller_with_rudder
      # ASSUMPTION: the paper gives this region only as a figure (Fig. 9), with
      # forward forces up to about 8 N. Forward mode: propeller thrust plus
      # rudder lift, a circular sector around "ahead" (180 deg) of radius
      # 8.0 N and +/-35 deg of rudder, sampled as an inscribed polygon whose
      # edges lie at most max_error N inside the arc.
      - {mode: forward, shape: sector, angle_deg: 180.0, half_width_deg: 35.0, radius: 8.0, max_error: 0.05}
      # ASSUMPTION: reverse mode, the rudder gives no force astern: a segment
      # along the stern direction (0 deg), up to 5.5 N.
      - {mode: reverse, shape: segment, angle_deg: 0.0, t_min: 0.0, t_max: 5.5}
  - name: main_starboard    # No. 3, propeller with rudder, starboard (paper L_y = -0.075)
    type: propeller_rudder
    position: [-0.54, 0.075]
    regions: *propeller_with_rudder
