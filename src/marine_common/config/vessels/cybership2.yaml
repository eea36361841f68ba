# Cybership II, a 1:70 model of a supply vessel (23.8 kg, 1.255 m).
# The one vessel description of the project: the plant (marine_sim) reads all
# of it, the thrust allocator reads `thrusters`. Units: SI (kg, m, N, s).
# Frames: body FRD (x forward, y starboard), positions relative to the CG.
name: cybership2
# Froude scale lambda (full-scale length / model length): Cybership II is a 1:70 model. Limits
# and environments given at full scale are scaled by it (lengths / lambda, speeds / sqrt(lambda)).
scale: 70.0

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

# Wind (marine_common/wind_load.py; used only when a scenario has wind). Model scale.
#  - Coefficients: Blendermann (1994), J. Wind Eng. Ind. Aerodyn. 51, 339-351, the row of an
#    offshore supply vessel in his table (as Fossen 2021, Handbook of Marine Craft Hydrodynamics
#    and Motion Control, section 10.1, reprints it): CDt 0.90, CDl_AF 0.55 head wind and 0.80
#    stern wind, delta 0.55 (kappa 1.2 is for roll: not used in 3 DOF).
#  - Areas: ASSUMPTION. No projected areas of Cybership II above water are published. They are
#    estimated for the full-scale supply vessel it models (1.255 m x 70 = 88 m long, 0.29 m x 70 =
#    20.3 m wide): frontal 300 m^2 (the beam times 15 m of hull and superstructure above water),
#    lateral 850 m^2 (the length times 9.7 m on average), the lateral centroid 8 m ahead of midships
#    (a supply vessel's superstructure is forward). Froude-scaled: areas / 70^2, lengths / 70.
wind:
  frontal_area_m2: 0.0612       # 300 m^2 / 70^2
  lateral_area_m2: 0.1735       # 850 m^2 / 70^2
  length_overall_m: 1.255
  lateral_centroid_m: 0.114     # 8 m / 70
  cd_t: 0.90
  cd_l_af_bow: 0.55
  cd_l_af_stern: 0.80
  delta: 0.55

# Waterline (marine_common/wave_drift.py; used only when a scenario has waves): a polygon of
# [x forward, y starboard] (m) about the CG. ASSUMPTION: no waterline of Cybership II is published.
# It is 1.255 m by 0.29 m (L and B), midships 0.046 m aft of the CG (xg); a square stern, parallel
# sides to 0.10 m ahead of the CG, then a bow that closes to a point at the fore end.
waterline:
  - [-0.6735, -0.145]
  - [0.10, -0.145]
  - [0.40, -0.10]
  - [0.5815, 0.0]
  - [0.40, 0.10]
  - [0.10, 0.145]
  - [-0.6735, 0.145]

# Thruster dynamics (marine_common/actuator_model.py), used when a run asks for them (scenario
# `actuators: vessel`; the paper has none). Full-scale practice Froude-scaled to this 1:70 model
# (times / sqrt(70) = / 8.37, angular rates x 8.37):
#  - rudder turn rate: SOLAS Ch. II-1 Reg. 29 asks a main steering gear to put the rudder from
#    35 deg on one side to 30 deg on the other within 28 s (2.3 deg/s); 5 deg/s full scale is taken
#    as the fastest usual gear: 41.8 deg/s here;
#  - shaft response (ASSUMPTION, no published figure for this model): a time constant of 2 s and
#    10 s from zero to full thrust at full scale: 0.24 s and 1.2 s here, the force rate being the
#    thruster's largest thrust over 1.2 s (8 N / 1.2 s for a main propeller, 6.76 N / 1.2 s for the
#    tunnel thruster);
#  - no min_mode_time_s (the least time between two shaft reversals): on the paper's ellipse with
#    these dynamics, 1 s of it left 23 reversals after t = 20 s and 5.4 mm RMS (100-200 s); the
#    allocator's switching penalty (1, in config/scenarios/paper_ellipse_actuators.yaml) left none
#    and 0.43 mm, with or without it, and 7.0 mm instead of 92 mm over 30-60 s without it.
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
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 5.63}
# Numbering (Nos. 1-3 as in the paper's Table 2, Table 3 and Figs. 10-13): the
# paper's Table 2 puts No. 2 at L_y = +0.075 m and No. 3 at L_y = -0.075 m, but
# its L_y is positive to port, not starboard as in our FRD frame:
#  - its angles grow counter-clockwise seen from above, the positive sense of a
#    z-up frame, in which y (x forward) points to port;
#  - its Fig. 10 uses combinations 1 and 2 only, so by Table 3 No. 3 is the
#    propeller that goes astern, and Fig. 12 keeps No. 2 in forward mode
#    throughout; run on this model, it is the starboard propeller that goes
#    astern (combination usage in docs/results.md).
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
    dynamics: &main_propeller
      {time_constant_s: 0.24, force_rate_n_per_s: 6.67, angle_rate_deg_per_s: 41.8}
  - name: main_starboard    # No. 3, propeller with rudder, starboard (paper L_y = -0.075)
    type: propeller_rudder
    position: [-0.54, 0.075]
    regions: *propeller_with_rudder
    dynamics: *main_propeller
