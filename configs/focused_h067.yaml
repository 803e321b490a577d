# Freak wave (focused wave group) in a still-water depth of 0.67 m, no platform (paper 4.2;
# numerics §9–10). The paper's measured paddle records are not available: the paddle record
# focused_h067_paddle.csv next to this file was synthesised by linear theory from the
# wavemaker.focused parameters below (JONSWAP/NewWave amplitudes, 0.35-1.0 Hz, peak at the
# paper's characteristic period T = 1.563 s), tuned with validation/focused_tuning.py so that the
# second-order (Stokes) crest at WG3 (x = 11.104 m) is 0.19 m and the crest passes the deck front (x = 12.757 m)
# at t = 18.7 s; theoretical focus x = 12.45 m (paper). Regenerate it with
#   python -m taichi_sph.wavemaker configs/focused_h067.yaml --source focused --dt 0.01 \
#       --end-time 24 --out configs/focused_h067_paddle.csv
# A measured record (t [s], x [m]) can replace the CSV without any other change.
case:
  name: focused_h067
  end_time: 20.0            # s; the group focuses near t = 18.6 s
  reference_depth: 0.67      # m, still-water depth H
resolution:
  h_over_dx: 25             # H/dx (--resolution 50 for the acceptance run, 200 = the paper's)
physics:
  gravity: [0.0, -9.81]     # u_ref defaults to sqrt(g H): c_w = 10 sqrt(g H) (eq. 9)
wavemaker:
  source: file
  file: focused_h067_paddle.csv
  focused:                  # how the CSV was made (used by --source focused)
    focus_x: 12.45          # m, theoretical focus (paper 4.2)
    focus_time: 18.5394       # s, tuned: crest at x = 12.757 m at t = 18.7 s
    crest: 0.158358             # m, tuned: crest 0.19 m at WG3 to second order (linear 0.15 m)
    f_min: 0.35             # Hz
    f_max: 1.0              # Hz
    components: 40
    spectrum: jonswap
    f_peak: 0.6398          # Hz, 1 / 1.563 s
    gamma: 3.3
    ramp_up: 1.5            # s
    ramp_down: 2.0          # s
    duration: 24.0          # s, paddle at rest after this
fluid:
  - name: water
    box: [0.0, 0.0, 22.0, 0.67]
    pressure: hydrostatic
walls:
  - name: flume
    type: tank
    box: [-0.4, 0.0, 22.0, 1.2]     # room behind the piston for its stroke
  - name: piston
    type: rectangle
    box: [-0.16, 0.0, 0.0, 1.2]     # front face at the home position x = 0
    motion: {type: wavemaker}
absorbers:
  - name: absorber
    box: [15.38, -0.2, 22.0, 1.6]   # 6.62 m = 2 lambda (paper: lambda = 3.312 m) at the end
    alpha: 0.6
    ramp: +x
    ramp_length: 2.0
probes:
  gauges:
    - {name: WG1, x: 6.894}
    - {name: WG2, x: 9.659}
    - {name: WG3, x: 11.104}
    - {name: DECK, x: 12.757}     # where the platform's front face will be
  velocity:
    - {name: V1, position: [6.847, 0.47]}     # 0.2 m below still water
    - {name: V2, position: [11.269, 0.47]}
output:
  snapshot_interval: 0.5
  probe_interval: 0.02
  diagnostics_interval: 0.1
  checkpoint_interval: 2.0
runtime:
  escaped: remove          # spray that leaves the domain is removed and counted (diagnostics.csv)
