# Internal state of the ship controller for one step (paper section 2.3).
#
# header.stamp: sim time of the /odom it answers; header.frame_id: "world_ned".
# 3-vectors named eta* / e_c / zeta are [x, y, psi] in the earth frame NED:
# positions in m, heading in rad; their rates in m/s and rad/s.
# Generalized forces in the body frame FRD (force.x surge X [N], force.y sway Y [N],
# torque.z yaw N [Nm]).

std_msgs/Header header
string law                          # "rbfnn" (paper) or "pid" (baseline)
string mode                         # auto_track, auto_position, auto_heading or joystick (modes.py)
string commanded_by                 # the station in command: "" none (the scenario's reference),
                                    # "script" the scenario's scripted pilot, else a station's name

float64[3] eta                      # measured pose [m, m, rad], heading wrapped to (-pi, pi]
float64[3] eta_d                    # reference pose [m, m, rad], heading continuous
float64[3] eta_d_dot                # reference rate [m/s, m/s, rad/s]
float64[3] eta_error                # eta - eta_d [m, m, rad], heading wrapped to (-pi, pi]
float64[3] e_c                      # velocity error eta_c_dot - eta_dot, eq. (12) [m/s, m/s, rad/s]
                                    # (pid: eta_dot - eta_d_dot)
float64[3] eta_c_dot                # virtual velocity, eq. (10) [m/s, m/s, rad/s] (pid: eta_d_dot)
float64[3] eta_c_ddot               # its analytic derivative [m/s^2, m/s^2, rad/s^2]; the network input is
                                    # X = [eta_c_ddot, eta_c_dot] (eq. (15)) before normalization
float64[3] f_hat                    # NN output W^T r(X), eq. (15), earth frame [N, N, Nm] (pid: zeros)

geometry_msgs/Wrench tau_commanded  # the published /tau: J^-1 tau_eta, eq. (16), after the force box
geometry_msgs/Wrench limit_shortfall  # the allocator's limit-caused shortfall for the previous step's command
bool limit_shortfall_known            # false: no status for that step (limit_shortfall is zero then)
float64[3] anti_windup_state        # rbfnn: zeta, the auxiliary state driven by the force the limits cut
                                    # (force box + limit_shortfall)
                                    # [m/s, m/s, rad/s]; pid: integral of the body-frame pose error
                                    # [m s, m s, rad s]
float64 weight_norm                 # Frobenius norm of the weight estimate W (n x 3)
uint64 rejected_inputs              # /odom and status messages rejected since start

float64[3] pilot_command            # the pilot's part used this step, body frame FRD [surge, sway, yaw],
                                    # each in [-1, 1] (after the clamp, the dead man and the ramp)
bool pilot_fresh                    # a pilot command came within pilot_timeout_s (the dead man is held)
float64[3] setpoint                 # auto_position: the jogged setpoint [m, m, rad]; else eta_d
bool switch_transfer                # after a switch, the command still moves toward the new mode's
uint64 pilot_refused                # pilot commands and mode requests refused since start (malformed,
                                    # burst, unknown mode, input missing)
uint64 pilot_ignored                # pilot commands from a station not in command, since start
uint64 pilot_clamped                # pilot commands with a value past +/-1, clamped, since start
