# A 2 x 2 sweep of tiny runs for the sweep's tests (tests/test_sweep.py): a shared stage (the
# hydrostatic tank to 0.03 s at H/dx 8) and four runs branched from it with TIC on/off x two
# density diffusion coefficients; `broken` fails at its start (a domain smaller than the tank).
sweep: tiny
description: hydrostatic tank at H/dx 8, TIC x delta, branched from one stage
set:
  resolution.h_over_dx: 8
  output.snapshot_interval: 0.0
  output.checkpoint_interval: 0.02
stages:
  tank:
    case: ../../configs/hydrostatic.yaml
    set: {case.end_time: 0.03}
runs:
  - case: ../../configs/hydrostatic.yaml
    branch_from: tank
    set: {case.end_time: 0.06}
    grid:
      scheme.tic: [true, false]
      scheme.delta: [0.1, 0.05]
  - case: ../../configs/hydrostatic.yaml
    zip:
      runtime.domain: [[0.0, 0.0, 0.5, 0.5]]
      tag.label: [broken]
figures:
  - {name: "bottom mean [Pa]", family: pressure, column: bottom, stat: mean}
  - {name: "bottom last [Pa]", family: pressure, column: bottom, stat: last}
