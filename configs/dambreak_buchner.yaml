# Dam break against a vertical wall (Buchner 2002; Marrone et al. 2011), numerics §11.
# Column H = 0.6 m high and 2H wide at the left wall of a tank 5.366H long; pressure sensors on the
# downstream (right) wall. Reference data: validation/data/buchner2002_P1.csv, _P2.csv (experiment)
# and decourcy2024_wall_*mm.csv (converged delta-SPH).
case:
  name: dambreak_buchner
  end_time: 1.75            # s; t sqrt(g/H) = 7.1
  reference_depth: 0.6      # m, H
resolution:
  h_over_dx: 40
physics:
  gravity: [0.0, -9.81]
  u_ref: 4.852              # m/s, 2 sqrt(gH): the front speed sets Ma = 0.1 (numerics §2)
fluid:
  - name: column
    box: [0.0, 0.0, 1.2, 0.6]
    pressure: hydrostatic
walls:
  - name: tank
    type: tank
    box: [0.0, 0.0, 3.2196, 3.0]   # 5.366 H long, 5 H high: at H/dx = 80 the run-up jet
                                   # passes 1.8 m (3 H) and would leave an open tank
probes:
  pressure:
    # sensor faces on the right wall: P1 spans 0.07-0.16 m (centre 0.19 H), P2 assumed to be a
    # sensor of the same 0.09 m height with its top at 0.584 m
    - {name: P1, segment: [[3.2196, 0.07], [3.2196, 0.16]], samples: 9}
    - {name: P2, segment: [[3.2196, 0.494], [3.2196, 0.584]], samples: 9}
    # the 8.4 mm sensors of De Courcy et al. (2024), centred 30, 60 and 160 mm up the same wall:
    # their converged delta-SPH (validation/data/decourcy2024_wall_*mm.csv) maps the pressure
    # along the wall that P1 samples at one height
    - {name: DC30, segment: [[3.2196, 0.0258], [3.2196, 0.0342]], samples: 3}
    - {name: DC60, segment: [[3.2196, 0.0558], [3.2196, 0.0642]], samples: 3}
    - {name: DC160, segment: [[3.2196, 0.1558], [3.2196, 0.1642]], samples: 3}
output:
  snapshot_interval: 0.05
  probe_interval: 0.0
  diagnostics_interval: 0.05
  checkpoint_interval: 0.5
