# Two-layer hydrostatic tank (numerics §11, §13): water below, air above, in a closed tank.
# Reproduces p = p_s + rho_w g (H - y) in the water and p = rho_a g (H_top - y) in the air
# (p = 0 at the lid), a flat interface, and every particle staying on its side.
case:
  name: hydrostatic_air
  description: 0.5 m of water under 0.3 m of air in a closed 1 m wide tank
  end_time: 2.0            # s; t sqrt(g/H) = 8.9
  reference_depth: 0.5     # m, H (water depth)
resolution:
  h_over_dx: 20
physics:
  gravity: [0.0, -9.81]
scheme:
  interface_pressure: density_weighted   # still water: the default sum form lifts the air
                                         # by ~270 Pa (numerics §13)
fluid:
  - name: water
    box: [0.0, 0.0, 1.0, 0.5]
    pressure: hydrostatic
    surface_pressure: 3.7962   # Pa: the air column's weight, 1.29 * 9.81 * 0.3
  - name: air
    phase: air
    box: [0.0, 0.5, 1.0, 0.8]
    pressure: hydrostatic
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 1.0, 0.8]
    lid: true
probes:
  pressure:
    - {name: bottom, position: [0.5, 0.0]}
    - {name: mid, position: [0.5, 0.25]}
    - {name: air_mid, position: [0.5, 0.65]}
  gauges:
    - {name: G, x: 0.5}
output:
  snapshot_interval: 0.5
  diagnostics_interval: 0.05
  checkpoint_interval: 1.0
