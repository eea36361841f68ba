# What the thrust allocator may use (paper section 3): published when the node starts and on every
# reconfiguration (an announced thruster state coming due, a detected fault, ~/set_thruster_state),
# latched (transient local), so that a reader joining later gets the one in force.
#
# header.stamp: sim time from which it holds (the step whose QPs it first shapes);
# header.frame_id: "base_link_frd". Generalized forces as in AllocationStatus.

std_msgs/Header header
string[] thrusters_in_use            # thrusters the QPs may use (not announced or detected failed)
bool degraded                        # some thruster is failed or derated
geometry_msgs/Wrench attainable_min  # per-axis bounds of B U over the usable regions [N, N, Nm]: each
geometry_msgs/Wrench attainable_max  # axis alone (a box around the attainable set, not all corners reachable)
geometry_msgs/Wrench axis_min        # the most negative pure force of each axis with the other two at zero
geometry_msgs/Wrench axis_max        # and the largest (the capability LP along -e_i and +e_i) [N, N, Nm]:
                                     # what a joystick's full deflection asks for on that axis
