# What a DP operator reads, every publish_period_s of sim time (marine_operator/guidance).
#
# header.stamp: sim time of the controller step it reads; header.frame_id: "base_link_frd".

std_msgs/Header header
string mode                          # the controller's mode (ship_controller/modes.py)
string commanded_by                  # the station in command ("" none, "script" the scripted pilot)
string[] thruster_names              # vessel order
float64[] thruster_load              # |f| over the largest force of its region in f's direction (0 .. 10)
float64[] thruster_angle_deg         # the force's direction, paper convention (0 astern, counter-clockwise)
float64 command_utilization          # |tau| over the largest thrust in tau's direction (0 .. 10; 1: at capability)
float64 position_deviation_m         # |[x, y] - setpoint| [m]
float64 heading_deviation_deg        # psi - setpoint psi, wrapped [deg]
uint8 GREEN=0
uint8 AMBER=1
uint8 RED=2
uint8 limit_state                    # GREEN, AMBER (a warning active) or RED (an alarm active)
# The operational limits in force (model scale; guidance/limits.py), for a display's scales.
float64 position_warning_m
float64 position_alarm_m
float64 heading_warning_deg
float64 heading_alarm_deg
float64 thrust_load_warning          # fraction of a thruster's largest force in its direction
float64 thrust_load_alarm
# The online consequence analysis's latest answer (a run with --consequence; docs/consequence.md).
string consequence_static_worst      # the single failure that leaves the least thrust ("" no analysis)
float64 consequence_static_margin    # multiples of the load the thrusters hold after it (NaN: none, or no direction)
string consequence_dynamic_worst     # the failure predicted to move the ship most ("" no verdict)
float64 consequence_peak_position_m  # its predicted largest position deviation [m] (NaN: no verdict)
GuidanceAlarm[] active               # alarms raised and not cleared
GuidanceAlarm[] changed              # raised or cleared at this step
