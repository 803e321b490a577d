# Hydrostatic tank (numerics §11): a still water column must settle to p = rho0 g (H - y).
case:
  name: hydrostatic
  description: water column of depth H = 0.5 m at rest in a 1 m wide tank
  end_time: 4.6            # s; t sqrt(g/H) = 20.4
  reference_depth: 0.5     # m, H
resolution:
  h_over_dx: 25
physics:
  gravity: [0.0, -9.81]
fluid:
  - name: column
    box: [0.0, 0.0, 1.0, 0.5]
    pressure: hydrostatic
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 1.0, 0.8]
probes:
  pressure:
    - {name: bottom, position: [0.5, 0.0]}
    - {name: mid, position: [0.5, 0.25]}
  gauges:
    - {name: G, x: 0.5}       # still water: reads 0 (the level the column settles to)
  velocity:
    - {name: V, position: [0.5, 0.25]}
output:
  snapshot_interval: 1.0
  diagnostics_interval: 0.1
  checkpoint_interval: 1.0
