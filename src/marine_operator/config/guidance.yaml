# guidance parameters: the operator's guidance of the running graph (docs/pilot.md).
# Written by scripts/write_parameter_files.py from marine_operator.guidance.config.GuidanceConfig: edit it there.
/**:
  ros__parameters:
    # Vessel description ('' the default); its scale sets the default limits
    vessel_file: ""
    # Sim seconds between two /guidance messages (a multiple of the plant's dt)
    publish_period_s: 0.1
    # Position deviation warning (m); 0: IMCA M 220's sample limit at the vessel file's scale
    # (guidance/limits.py)
    position_warning_m: 0.0
    # Position deviation alarm (m); 0: IMCA M 220's sample limit at the vessel file's scale
    # (guidance/limits.py)
    position_alarm_m: 0.0
    # Heading deviation warning (deg); 0: IMCA M 220's sample limit at the vessel file's scale
    # (guidance/limits.py)
    heading_warning_deg: 0.0
    # Heading deviation alarm (deg); 0: IMCA M 220's sample limit at the vessel file's scale
    # (guidance/limits.py)
    heading_alarm_deg: 0.0
    # Thruster load warning (fraction); 0: IMCA M 220's sample limit at the vessel file's scale
    # (guidance/limits.py)
    thrust_load_warning: 0.0
    # Thruster load alarm (fraction); 0: IMCA M 220's sample limit at the vessel file's scale
    # (guidance/limits.py)
    thrust_load_alarm: 0.0
