# What the worst single failure would do to the ship now (marine_bringup/consequence, docs/consequence.md).

std_msgs/Header header          # stamp: the sim time of the load estimate (static) analysed
float64[3] load                 # the estimated environmental load the thrusters hold now [N, N, Nm], body frame
float64[3] load_ahead           # the load on its trend load_lead_s ahead [N, N, Nm]: the checks answer for both
float64 load_lead_s             # how far ahead [s] (load_lead_s parameter)
bool load_has_direction         # false: too small to have one (the cases give their worst direction)
float64 static_alarm_margin     # the margin below which a case alarms (static_margin parameter)
bool static_alarm               # some case's static margin is below it
string static_worst             # the case of the smallest margin ("" none)

float64 dynamic_cut_s           # sim time of the snapshot the dynamic verdicts come from; -1: none yet
float64 dynamic_age_s           # how far that cut is behind this message's stamp [s]
float64[3] dynamic_load         # the load those runs started from [N, N, Nm], body frame (scripts/consequence.py redoes them)
float64[3] dynamic_load_rate    # its trend [N/s, N/s, Nm/s], followed for dynamic_load_lead_s, then held
float64 dynamic_load_lead_s     # [s]
float64 dynamic_wall_s          # that update's wall time, first task submitted to last result [s]
bool dynamic_late               # the last update was not done when the next was due
string dynamic_state            # "verdict", or "no verdict: <why>" (refused snapshot, late, waiting)
bool dynamic_alarm              # some case's dynamic verdict is alarm
string dynamic_worst            # the case of the largest predicted position peak ("" none)
uint64 cuts_analysed            # cuts analysed since start
uint64 cuts_skipped             # cuts that came while an analysis ran and were not analysed
uint64 cuts_refused             # cuts refused (stale, non-finite, another vessel, incomplete)

ConsequenceCase[] cases
