# One alarm against an operational limit (marine_operator/guidance/alarms.py).

string name          # "position", "heading", "thrust_load <thruster>", "consequence_static" or "consequence_dynamic"
uint8 WARNING=1
uint8 ALARM=2
uint8 level
float64 raised_s     # sim time it was raised [s]
float64 cleared_s    # sim time it was cleared [s]; -1 while active
float64 value        # the value when raised [m, deg, load fraction; consequence_static: its margin]
float64 limit        # the limit it reached, same unit (consequence_static: the margin it fell below)
