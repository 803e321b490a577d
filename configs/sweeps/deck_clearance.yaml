# The deck-clearance study (paper §6; numerics §10): H = 0.70 m, the deck's bottom at
# H_b = 0.7485 / 0.7785 / 0.7985 m above the flume bed (0.0485 / 0.0785 / 0.0985 m above still
# water). The flume runs once, to 16 s (before the group's first touch); each deck case starts
# from its water there (simulate --start-from) and runs to 20 s, through slam and suction.
# Paper: green water V_G max 0.022 / 0.017 / 0.014 m^3/m, F_x max ~900 N/m at H_b = 0.7785 m.
#   python -m taichi_sph.sweep configs/sweeps/deck_clearance.yaml [--workers N]
sweep: deck_clearance
description: >-
  H = 0.70 m, deck clearance 0.0485 / 0.0785 / 0.0985 m, single phase, TIC on, from one flume
  precursor (0-16 s)
set:
  resolution.h_over_dx: 25       # the paper's is 100-200 (a GPU's work)
stages:
  flume:                         # the flume without the deck; its 16 s snapshot starts each case
    case: ../focused_h070_sph.yaml
    set: {case.end_time: 16.0, output.snapshot_interval: 0.5}
runs:
  start_from: flume
  start_at: 16.0
  zip:
    case: [../h070_single.yaml, ../h070_hb07785.yaml, ../h070_hb07985.yaml]
    tag.clearance_m: [0.0485, 0.0785, 0.0985]
plots:
  - {x: tag.clearance_m, y: ["V_G max [m3/m]", "Fx max [N/m]", "Fy max (lift) [N/m]", "Fy min (suction) [N/m]"]}
