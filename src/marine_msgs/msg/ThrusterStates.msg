# The thrusters' actual forces at the start of one plant step (marine_sim, every step).
#
# header.stamp: sim time t_k of the state, the stamp of the /odom published with it; the
# allocator plans the step it answers from this state (thruster feedback).
# header.frame_id: body frame, "base_link_frd".
std_msgs/Header header
bool commanded                         # a command was in force over the step that ended at t_k (the
                                       # step before); false: zero thrust (none yet, or a stale one)
builtin_interfaces/Time command_stamp  # the stamp of that command (zero when not commanded)
bool command_in_time                   # that command answered the step it was applied over
                                       # (command_stamp = t_k - dt): the plan was the plant's
ThrusterState[] thrusters              # one entry per thruster, in the vessel description's order
