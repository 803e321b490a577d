# Regular-wave test of the numerical flume (paper 4.1; numerics §9–10): still water 0.5 m,
# T = 1.5 s, H = 0.1 m (kh = 1.112, lambda = 2.825 m) from linear piston theory, no platform.
# Gauges and velocity probes at the paper's positions; a 2 lambda absorber (alpha = 0.6, ramped
# over its first 2 m) ends the flume. Resolution study: benchmarks/regular_wave_study.py.
# The paper drives its paddle with the laboratory's record, which gives 0.1 m at the gauges; here
# the stroke asks for 0.1 m at WG1 (target_x), and the flume is 20.5 m long so that no reflection
# from the absorber is back at WG1 before its five measured periods end (16.3 s > 15.4 s).
case:
  name: regular_h050
  end_time: 20.0            # s: ramp (3 s) + travel to WG3 (~8 s at c_g = 1.40 m/s) + 5 periods;
                            # from 16.9 s the absorber's reflection is back at R1/R2 (2 periods)
  reference_depth: 0.5      # m, still-water depth H
resolution:
  h_over_dx: 25             # H/dx (paper: 25, 50, 100; --resolution 50 for the acceptance run)
physics:
  gravity: [0.0, -9.81]     # u_ref defaults to sqrt(g H): c_w = 10 sqrt(g H) = 22.1 m/s (eq. 9)
wavemaker:
  source: regular
  regular:
    height: 0.1             # m, target wave height
    target_x: 6.894         # m, at WG1: the stroke makes up the artificial viscosity's decay to
                            # there (x 1.114 at H/dx = 25, x 1.055 at 50); null = at the paddle
    period: 1.5             # s
    ramp: 3.0               # s, two periods
    second_order: false
fluid:
  - name: water
    box: [0.0, 0.0, 20.5, 0.5]
    pressure: hydrostatic
walls:
  - name: flume
    type: tank
    box: [-0.3, 0.0, 20.5, 0.9]     # room behind the piston for its stroke
  - name: piston
    type: rectangle
    box: [-0.1, 0.0, 0.0, 0.9]      # front face at the home position x = 0
    motion: {type: wavemaker}
absorbers:
  - name: absorber
    box: [14.85, -0.2, 20.5, 1.2]   # 2 lambda = 5.65 m at the end of the flume
    alpha: 0.6
    ramp: +x
    ramp_length: 2.0
probes:
  gauges:
    - {name: WG1, x: 6.894}
    - {name: WG2, x: 9.659}
    - {name: WG3, x: 11.104}
    # a pair for the two-gauge reflection analysis (Goda & Suzuki 1976): the paper's gauges are
    # spaced by ~1, 2 and 3 half-wavelengths, where the method is singular; k dx = 1.11 here
    - {name: R1, x: 10.2}
    - {name: R2, x: 10.7}
  velocity:
    - {name: V1, position: [6.847, 0.3]}    # 0.2 m below still water
    - {name: V2, position: [11.269, 0.3]}
output:
  snapshot_interval: 0.5
  probe_interval: 0.02
  diagnostics_interval: 0.1
  checkpoint_interval: 2.0
runtime:
  escaped: remove          # spray that leaves the domain is removed and counted (diagnostics.csv)
