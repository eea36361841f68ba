# One single failure of a consequence analysis (marine_bringup/consequence, docs/consequence.md).

string name                   # the thruster's name, or the failure group's
string[] thrusters            # the thrusters it takes out

# Static: after the failure, how many times the present load the remaining thrusters make exactly.
float64 static_margin         # lambda* / |load|; NaN: no load with a direction (then see the next)
float64 worst_direction_capability  # no load: the smallest lambda* around the compass [N or Nm]; else NaN
bool static_holds             # static_margin >= the analysis's alarm margin, or no load

# Dynamic: the fast-time run of the graph from the snapshot, the failure at once, the load held.
bool dynamic_known            # false: no dynamic verdict for this cut (late, refused or not run)
string detection              # announced or detected (the worse of the two when both ran)
float64 peak_position_m       # largest deviation from the reference over the horizon [m]
float64 peak_position_after_s # when, after the failure [s]
float64 peak_heading_deg      # largest heading deviation [deg]
float64 peak_heading_after_s  # [s]
float64 recovery_s            # until inside the warning limits to the horizon's end [s]; inf: not
string verdict                # ok, warning or alarm (against the operational limits)
