# TIC on / off x single / two phase at H = 0.65 m (paper §5.2 and Figs. 14-15; numerics §3, §13):
# the classic delta-SPH against delta+-SPH with TIC, each without and with air around the deck
# (h065_air: air seeded at 18.2 s in a window round the deck, to 19.6 s). One flume precursor
# (0-16 s); the four deck runs start from its water at 16 s, so all meet the same wave.
# Paper: with TIC and air, two peaks on FP1 (compression and re-impact) and BP1 suction near
# -1.6 kPa; without TIC the suction is lost. The two-phase runs cost about 14 times the
# single-phase steps per second of flow from 18.2 s on (c_air = 340 m/s sets dt).
#   python -m taichi_sph.sweep configs/sweeps/tic_phase.yaml [--workers N]
sweep: tic_phase
description: >-
  H = 0.65 m, TIC on / off x single / two phase, from one flume precursor (0-16 s)
set:
  resolution.h_over_dx: 25
stages:
  flume:
    case: ../focused_h065.yaml
    set: {case.end_time: 16.0, output.snapshot_interval: 0.5}
slam:                            # with air the lift stays near 100 N/m (cushioned): a lower mark
  impact_load: 50.0              # N/m, the filtered F_y rise that marks the slam
runs:
  start_from: flume
  start_at: 16.0
  grid:
    case: [../h065.yaml, ../h065_air.yaml]
    scheme.tic: [true, false]
