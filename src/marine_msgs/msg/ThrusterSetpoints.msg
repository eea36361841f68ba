# Setpoints of all thrusters for one control step (thrust allocator output).
#
# header.stamp: sim time of the /odom step this command answers (lockstep
#               matching uses it); header.frame_id: body frame, "base_link_frd".
std_msgs/Header header
ThrusterSetpoint[] thrusters   # one entry per thruster, in the vessel description's order
