# A free patch of water drifting slowly 20 m from the origin (the far end of a flume) at the
# paper's finest spacing of the 0.65 m case, H/dx = 200 (dx = 3.25 mm): no gravity, no walls,
# uniform velocity 2 mm/s. Every particle must move by u t. One step moves it by u dt =
# 0.64 µm, a third of a float32 position's resolution at x = 20 m (1.9 µm): plain f32
# positions do not move at all (numerics §7; tests/test_numerics.py).
case:
  name: drifting_patch
  end_time: 0.1
  reference_depth: 0.65     # m: sets c0 = 10 sqrt(g H) = 25 m/s, the flume's sound speed
resolution:
  h_over_dx: 200            # dx = 3.25 mm
physics:
  gravity: [0.0, 0.0]
  u_ref: 0.002              # m/s
  water:
    c0: 25.25               # m/s, 10 sqrt(g 0.65)
fluid:
  - {name: patch, box: [20.0, 0.0, 20.065, 0.065], velocity: [0.002, 0.0]}
runtime:
  domain: [19.9, -0.1, 20.2, 0.2]
output:
  snapshot_interval: 0.0
  checkpoint_interval: 0.05 # s: the test compares the two checkpoints
