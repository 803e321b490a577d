# Hydrostatic tank in 3D (case.dim = 3, z up): a still water column must settle to
# p = rho0 g (H - z), as configs/hydrostatic.yaml does in 2D. Boxes are [x0, y0, z0, x1, y1, z1].
case:
  name: hydrostatic_3d
  description: water column of depth H = 0.2 m at rest in a 0.2 m x 0.2 m tank
  dim: 3
  end_time: 2.9            # s; t sqrt(g/H) = 20.3
  reference_depth: 0.2     # m, H
resolution:
  h_over_dx: 10            # 1,000 fluid particles; --resolution 20: 8,000
physics:
  gravity: [0.0, 0.0, -9.81]
fluid:
  - name: column
    box: [0.0, 0.0, 0.0, 0.2, 0.2, 0.2]
    pressure: hydrostatic
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 0.0, 0.2, 0.2, 0.3]
probes:
  pressure:
    - {name: bottom, position: [0.1, 0.1, 0.0]}
    - {name: mid, position: [0.1, 0.1, 0.1]}
  gauges:
    - {name: G, x: 0.1}       # at mid-span (y = 0.1 m): reads 0 in still water
output:
  snapshot_interval: 1.45
  diagnostics_interval: 0.1
  checkpoint_interval: 2.9
