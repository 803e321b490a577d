# Air compression (numerics §11, §13): a closed box of air compressed by a piston.
# Reproduces the adiabatic Tait law of the air, p = B [(V0/V)^gamma - 1], B = rho0 c0^2 / gamma,
# through a 30 % compression at a piston speed far below the air's sound speed (quasi-static).
case:
  name: air_compression
  description: 0.4 m x 0.4 m of air under a piston that moves down by 0.12 m in 0.2 s
  end_time: 0.2            # s; the piston's half period: V = 0.7 V0
  reference_depth: 0.4     # m: sets dx
resolution:
  h_over_dx: 32            # 5 % at 16, 2.2 % at 32: docs/validation.md
physics:
  gravity: [0.0, -9.81]
fluid:
  - name: air
    phase: air
    box: [0.0, 0.0, 0.4, 0.4]
    pressure: hydrostatic
walls:
  - name: box
    type: tank
    box: [0.0, 0.0, 0.4, 0.8]
  - name: piston           # spans the box and its side walls: the air has no gap to leave by
    type: rectangle
    box: [-0.1, 0.4, 0.5, 0.6]
    force: true
    motion:
      type: sine           # d(t) = A (1 - cos(2 pi t / T)): starts at rest, 2A down at T/2
      amplitude: [0.0, -0.06]
      period: 0.4
      phase: -1.5707963267948966
probes:
  pressure:
    - {name: P, position: [0.2, 0.1]}
output:
  snapshot_interval: 0.05
  probe_interval: 0.002
  diagnostics_interval: 0.01
