# configs/dambreak_square.yaml extruded in y: a 4-particle-wide channel with free-slip side walls
# at a/dx = 20, run to t sqrt(g/a) = 2.55. The flow is two-dimensional, so the 3D scheme must
# reproduce the 2D run of the same case (tests/test_three_d.py).
extends: ../../configs/dambreak_square.yaml
case:
  name: dambreak_square_3d
  dim: 3
  end_time: 0.515           # s; t sqrt(g/a) = 2.55
resolution:
  h_over_dx: 20
physics:
  gravity: [0.0, 0.0, -9.81]
fluid:
  - name: column
    box: [0.0, 0.0, 0.0, 0.4, 0.08, 0.4]
    pressure: hydrostatic
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 0.0, 2.0, 0.08, 0.45]
output:
  snapshot_interval: 0.515
probes:
  front:
    - {name: front, bottom: 0.0, origin: 0.0}                     # the 2D case's probe: 8 neighbours
    - {name: lead, bottom: 0.0, origin: 0.0, min_neighbours: 0}   # the leading particle
