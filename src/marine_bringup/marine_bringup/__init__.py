"""Running the graph end to end: scenarios, the orchestrator, the recorder, bags, metrics, plots.

``scenario`` (pure): scenario files to per-node parameters.
``orchestrator``: starts the three nodes and the recorder, runs, stops, reports.
``recorder``: a rosbag2 (MCAP) recorder node built on rosbags.
``bag``: reading a run's bag back (rosbags) into arrays.
``metrics`` (pure) and ``plots`` (matplotlib): the paper's figures and numbers.
"""
