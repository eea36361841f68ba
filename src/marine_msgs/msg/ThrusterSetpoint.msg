# The setpoint of one thruster, as produced by the thrust allocator
# (paper section 3.3: the QP's extended thrust pair, then its polar form).
#
# Body frame "base_link_frd": x forward (surge), y starboard (sway), z down.
# Angle convention of paper section 4.2: the direction of the force,
# 0 deg = toward the stern, increasing counter-clockwise seen from above:
# 90 deg = starboard, 180 deg = ahead, 270 deg = port; range [0, 360).

# Thruster types (the vessel description's "type" key).
string TYPE_FIXED="fixed"
string TYPE_ROTATABLE="rotatable"
string TYPE_PROPELLER_RUDDER="propeller_rudder"

string name            # thruster name from the vessel description, e.g. "tunnel"
string type            # one of the TYPE_* values
string mode            # name of the region piece in use, e.g. "fixed", "forward", "reverse"
uint8 region           # 0-based index of that piece in the thruster's region list

float64 angle_deg      # force direction, paper convention above [deg], in [0, 360).
                       # In a line-segment mode (fixed axis) this is the axis angle of the mode.
float64 force_n        # thrust along angle_deg [N]. >= 0 in a polygon mode; in a line-segment
                       # mode it is the signed thrust along the fixed axis.
float64 force_surge_n  # Cartesian component u_x along body x (surge) [N] (paper eq. 30)
float64 force_sway_n   # Cartesian component u_y along body y (sway) [N] (paper eq. 30)
