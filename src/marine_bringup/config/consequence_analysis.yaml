# consequence_analysis parameters: what the worst single failure would do now (docs/consequence.md).
# Written by scripts/write_parameter_files.py from marine_bringup.consequence.config.ConsequenceConfig: edit it there.
/**:
  ros__parameters:
    # The allocator's vessel description ('' the default): thrusters, hull model, groups
    vessel_file: ""
    # Sim seconds between two static checks (one /consequence each)
    static_period_s: 1.0
    # Time constant of the load estimate's low-pass filters (s)
    load_window_s: 10.0
    # Sim seconds the load is followed along its trend: until the next answer is in and its
    # transient over
    load_lead_s: 30.0
    # A case alarms when its lambda* is below this multiple of the load
    static_margin: 1.0
    # A load below this fraction of the intact vessel's capability in its direction has no direction
    min_load_fraction: 0.001
    # Sim seconds between the loop's snapshots, so between two dynamic updates; 0: no dynamic check
    dynamic_period_s: 10.0
    # Sim seconds each dynamic run looks ahead
    horizon_s: 60.0
    # How the allocator learns of the failure: announced, detected or both
    detections: "announced detected"
    # Local worker processes for the dynamic runs (when no scheduler is given)
    workers: 2
    # A Dask scheduler's address (tcp://HOST:PORT) for the dynamic runs; '': local pool
    scheduler: ""
    # Fraction of wall time each dynamic run computes, in (0, 1]; below 1 it rests between its steps
    cpu_share: 1.0
    # A cut further than this behind the newest measurement is refused as stale (s)
    max_cut_age_s: 30.0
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
