# Freak-wave slamming on the fixed platform deck (paper 3, 5, 6; numerics §10), single phase
# (the main job h070.yaml without its air),
# still-water depth 0.70 m: the flume and paddle record of focused_h070_sph.yaml (the group
# tuned in SPH) plus the platform (0.5 m x 0.12 m, front face at x = 12.757 m, bottom at
# H_b = 0.7485 m above the flume bottom,
# its four pressure sensors, forces, green water and the sponge layer under it.
# --resolution 200 is the paper's H/dx; the default 25 runs on a laptop (about 15-25 min on 2
# cores). --set scheme.tic=false gives the classic delta-SPH of the paper's Figs. 14-15.
extends: focused_h070_sph.yaml
case:
  name: h070_single
  end_time: 20.0            # s: impact ~18.7 s, suction stage to ~19.5 s
walls:
  - name: flume
    type: tank
    box: [-0.4, 0.0, 22.0, 1.2]
  - name: piston
    type: rectangle
    box: [-0.16, 0.0, 0.0, 1.2]
    motion: {type: wavemaker}
  - name: platform
    type: rectangle
    box: [12.757, 0.7485, 13.257, 0.8685]   # H_b = 0.7485 m, 0.12 m high
    force: true                             # F_x, F_y per unit width -> probes/forces.csv
absorbers:
  - name: absorber
    box: [15.38, -0.2, 22.0, 1.6]
    alpha: 0.6
    ramp: +x
    ramp_length: 2.0
  - name: sponge              # bottom sponge under the deck (paper 2.3): thickness 0.1 H, 5 L
    box: [11.757, -0.2, 14.257, 0.07]
    alpha: 0.6                # the paper gives no value: the absorber's
probes:
  gauges:                     # the flume's gauges (no gauge through the deck)
    - {name: WG1, x: 6.894}
    - {name: WG2, x: 9.659}
    - {name: WG3, x: 11.104}
  # Deck sensors. ASSUMED positions (the paper's Fig. 1 with the real ones is not available):
  # FP1 low and FP2 high on the front face, BP1 near the front edge and BP2 mid-way along the
  # bottom. Each is a 10 mm face averaged over 5 points (a 5-10 mm transducer), on the face.
  pressure:
    - {name: FP1, segment: [[12.757, 0.7685], [12.757, 0.7785]], samples: 5}   # 25 mm above H_b
    - {name: FP2, segment: [[12.757, 0.8285], [12.757, 0.8385]], samples: 5}   # 85 mm above H_b
    - {name: BP1, segment: [[12.787, 0.7485], [12.797, 0.7485]], samples: 5}   # 35 mm behind front
    - {name: BP2, segment: [[13.002, 0.7485], [13.012, 0.7485]], samples: 5}   # mid-deck
  green_water:
    - {name: V_G, box: [12.757, 0.8685, 13.257, 3.0]}  # water above the deck (numerics §10)
  regions:
    - {name: under_deck, box: [12.757, 0.6485, 13.257, 0.7485]}   # 0.1 m below the deck: voids
output:
  snapshot_interval: 0.1
  probe_interval: 0.005
runtime:
  escaped: remove           # slam spray that leaves the domain is removed and counted
                            # (diagnostics.csv "escaped"), not a reason to stop the run
