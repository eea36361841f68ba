# DP station keeping at Beaufort 6 (strong breeze), the paper's hull (cybership2.yaml).
# The environment of DNV-ST-0111 (December 2021) Table 2-1 for DP capability number 6, at full
# scale: wind 13.8 m/s (1-hour mean at 10 m, NPD gusts), waves Hs 3.1 m and Tp 8.5 s (JONSWAP,
# gamma 3.3), current 0.75 m/s; all three co-linear, from the starboard beam (090 deg on a ship
# heading north). The plant Froude-scales them to the 1:70 model (docs/sea.md). The paper's
# Delta(t) is off: the sea is the only environment. The sea starts at full strength at t = 0:
# judge the station keeping after its transient (scripts/sea_station_keeping.py: from 100 s).
name: station_keeping_beaufort6
description: Station keeping at Beaufort 6 (DNV-ST-0111 Table 2-1, Froude-scaled), beam sea, the paper's hull (cybership2.yaml)
duration: 600.0          # s
dt: 0.01                 # s
mode: lockstep
initial_pose: [0.0, 0.0, 0.0]
initial_velocity: [0.0, 0.0, 0.0]
disturbance: none
sea:                     # full scale
  wind: {speed: 13.8, direction: 90.0, gust: npd, seed: 1}
  waves: {hs: 3.1, tp: 8.5, gamma: 3.3, direction: 90.0, seed: 1}
  current: {speed: 0.75, direction: 90.0}
reference:
  type: station_keeping
  station_target: [0.0, 0.0, 0.0]
nodes:
  thrust_allocator:
    overrides:
      solver: daqp
