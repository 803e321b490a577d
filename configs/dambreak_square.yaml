# Collapse of a square water column (Martin & Moyce 1952): surge front x/a against t sqrt(g/a).
# Reference data: validation/data/martin_moyce1952_square.csv.
case:
  name: dambreak_square
  end_time: 0.6             # s; t sqrt(g/a) = 2.7 with a = 0.4 m
  reference_depth: 0.4      # m, a
resolution:
  h_over_dx: 40
physics:
  gravity: [0.0, -9.81]
  u_ref: 3.962              # m/s, 2 sqrt(g a)
fluid:
  - name: column
    box: [0.0, 0.0, 0.4, 0.4]
    pressure: hydrostatic
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 2.4, 0.8]      # 6 a long
probes:
  front:
    - {name: front, bottom: 0.0, origin: 0.0}
output:
  snapshot_interval: 0.1
  probe_interval: 0.005
  checkpoint_interval: 0.0
