# The actual force of one thruster, as the plant's drive reports it (its rpm, pitch and angle
# turned into force), at the stamp of the ThrusterStates that holds it.
#
# Body frame "base_link_frd" and the angle convention of ThrusterSetpoint (paper section 4.2):
# the direction of the force, 0 deg toward the stern, counter-clockwise seen from above.

string name            # thruster name from the vessel description
string mode            # name of the region piece the thruster is in, e.g. "forward", "reverse"
uint8 region           # 0-based index of that piece in the thruster's region list
float64 angle_deg      # force direction [deg], [0, 360); a line-segment mode: its axis angle
float64 force_n        # thrust along angle_deg [N]; signed along the axis in a line-segment mode
float64 force_surge_n  # actual force along body x (surge) [N]
float64 force_sway_n   # actual force along body y (sway) [N]
