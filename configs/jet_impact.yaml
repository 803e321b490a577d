# Steady impingement of a 2D water jet on a vertical wall, against free-streamline theory
# (validation.references.impinging_jet_pressure): a slug of water b = 0.1 m deep and 1.5 m long
# slides at U = 1 m/s on a free-slip floor, without gravity, into the tank's right wall. The floor
# is the jet's plane of symmetry, so this is the upper half of a jet 2b wide. After the first
# contact (t = 0.2 s) and its water-hammer transient, the flow at the wall is steady until the
# slug's tail arrives (1.7 s): over t = 0.6-1.4 s the wall pressure should follow
# p / (rho U^2 / 2) = 1 - s^2, y = (4b / pi)(artanh s + arctan s), and the wall's horizontal force
# should equal the slug's momentum flux rho U^2 b = 100 N/m. It tests the wall (Adami pressure
# extrapolation, numerics §8) under an impact with a known answer, where the dam break has none.
case:
  name: jet_impact
  end_time: 1.45            # s: the slug's tail is at the wall at 1.7 s
  reference_depth: 0.1      # m, b
resolution:
  h_over_dx: 20             # particles across b (the default test runs 10)
physics:
  gravity: [0.0, 0.0]
  u_ref: 1.0                # m/s, U: c_w = 10 U
fluid:
  - {name: slug, box: [0.1, 0.0, 1.6, 0.1], pressure: zero, velocity: [1.0, 0.0]}
walls:
  - {name: tank, type: tank, box: [0.0, 0.0, 1.8, 2.0], force: true}
probes:
  pressure:                 # on the right wall's face, y / b = 0.1 ... 3
    - {name: y0.10b, position: [1.8, 0.01]}
    - {name: y0.25b, position: [1.8, 0.025]}
    - {name: y0.50b, position: [1.8, 0.05]}
    - {name: y0.75b, position: [1.8, 0.075]}
    - {name: y1.0b, position: [1.8, 0.10]}
    - {name: y1.5b, position: [1.8, 0.15]}
    - {name: y2.0b, position: [1.8, 0.20]}
    - {name: y3.0b, position: [1.8, 0.30]}
runtime:
  escaped: remove           # the first contact squirts a thin fast jet up the wall: spray that
                            # leaves the tank is removed (counted in diagnostics.csv)
output:
  snapshot_interval: 0.1
  probe_interval: 0.005
  checkpoint_interval: 0.0
