# Small dam break with air (numerics §13): a 0.3 m column collapses in a closed 1 m x 0.6 m tank
# filled with air. Checks that the two phases stay stable and apart in a violent flow.
case:
  name: dambreak_air_small
  description: a 0.3 m water column collapsing in a closed tank of air (numerics §13)
  end_time: 0.5
  reference_depth: 0.3
resolution:
  h_over_dx: 15
physics:
  gravity: [0.0, -9.81]
  u_ref: 3.43
fluid:
  - name: column
    box: [0.0, 0.0, 0.3, 0.3]
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 1.0, 0.6]
    lid: true
air:
  region: domain
  start_time: 0.0
output:
  diagnostics_interval: 0.01
  snapshot_interval: 0.02
