# What the thrust allocator did for one step (paper section 3.3, eq. (38)).
#
# header.stamp: sim time of the /tau it answers; header.frame_id: "base_link_frd".
# Generalized forces are in the body frame FRD: force.x = surge X [N],
# force.y = sway Y [N], torque.z = yaw moment N [Nm]; other fields are zero.
# The commanded tau itself is the /tau answered (also /controller_state tau_commanded), and
# tau = tau_achieved - slack. What the allocator may use (thrusters in use, the attainable force
# box) changes only on a reconfiguration: /allocation_capacity (AllocationCapacity), latched.

uint8 STATUS_OPTIMAL=0             # every combination solved (a failed QP re-solved by the robust
                                   # path) or ruled out by its bound: the optimum over all of them
uint8 STATUS_FALLBACK_PREVIOUS=1   # solver failed; previous valid setpoints reused
uint8 STATUS_FALLBACK_PROJECTED=2  # solver failed; least-squares solution projected into the regions
uint8 STATUS_REJECTED_INPUT=3      # /tau was malformed (non-finite); previous setpoints repeated
uint8 STATUS_UNCONSTRAINED=4       # the pinv baseline: regions ignored
uint8 STATUS_SUBOPTIMAL=5          # the best combination solved; others failed on both solver paths
                                   # and their bounds do not rule them out (named in status_text)

std_msgs/Header header
geometry_msgs/Wrench tau_achieved  # B U: what the setpoints produce (paper eq. 30); with actuator
                                   # dynamics, rate-aware: B f, what the thrusters deliver over the
                                   # step (what the plant applies), the setpoints being those that give f
geometry_msgs/Wrench slack         # S = B U - tau (paper eq. 38)
float64 slack_norm                 # Euclidean norm of S (mixed units: N and Nm)
geometry_msgs/Wrench limit_shortfall  # B U - B U_free: the part of S the thrust limits cause, zero when
                                      # none binds (U_free: the same QP without the limits; feeds the
                                      # controller's anti-windup). Fallbacks: all of S.

uint8 combination                  # region combination in use, 1-based, paper Table 3 numbering
float64 cost                       # U^T P U + S^T Q S + beta * ubar of the chosen combination
string solver                      # "osqp", "daqp" or "pinv"
uint8 status                       # one of STATUS_*
string status_text                 # solver's own status words and any fallback reason
float64 solve_time_us              # wall time of all combinations' solves this step [us]
float64 solve_cpu_time_us          # the allocator thread's CPU time for the same [us]: what the step
                                   # cost, without the time the thread was preempted
uint32 iterations                  # solver iterations summed over the combinations
float64 max_region_violation_n     # largest region constraint violation of the setpoints [N]
uint64 rejected_inputs             # /tau messages rejected since start
