# The water-depth study (paper §5-6; numerics §10): still water H = 0.65 / 0.67 / 0.70 m under
# the same deck (H_b = 0.7485 m: clearance 0.0985 / 0.0785 / 0.0485 m), each depth's focused
# group from its own paddle record. One flume precursor per depth (0-16 s); each deck case starts
# from it and runs to 20 s. Paper: BP1 suction about -1.6 kPa at H = 0.65 m; green water and
# loads grow as the clearance shrinks.
#   python -m taichi_sph.sweep configs/sweeps/depths.yaml [--workers N]
sweep: depths
description: >-
  H = 0.65 / 0.67 / 0.70 m under the deck at H_b = 0.7485 m, single phase, TIC on, one flume
  precursor per depth (0-16 s)
set:
  resolution.h_over_dx: 25
stages:
  flume_h065: {case: ../focused_h065.yaml, set: {case.end_time: 16.0, output.snapshot_interval: 0.5}}
  flume_h067: {case: ../focused_h067.yaml, set: {case.end_time: 16.0, output.snapshot_interval: 0.5}}
  flume_h070: {case: ../focused_h070_sph.yaml, set: {case.end_time: 16.0, output.snapshot_interval: 0.5}}
runs:
  start_at: 16.0
  zip:
    case: [../h065.yaml, ../h067.yaml, ../h070_single.yaml]
    start_from: [flume_h065, flume_h067, flume_h070]
    tag.depth_m: [0.65, 0.67, 0.70]
plots:
  - {x: tag.depth_m, y: ["Fx max [N/m]", "Fy max (lift) [N/m]", "Fy min (suction) [N/m]", "BP1 min [Pa]", "V_G max [m3/m]"]}
