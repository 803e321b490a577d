# Water exit of a flat plate (numerics §8, the wall rules under suction): a rigid plate of
# half-width a = 0.2 m lies on still water 0.4 m deep and is pulled up from rest with
# acceleration 5 m/s^2 (decaying as cos(2 pi t / T)). The water under it is held in tension and
# follows; the plate's F_y is the suction of an added mass, rho pi a^2 / 2 on deep water at the
# first instant. Reference: linear potential flow in the same tank, with gravity, solved in time
# (python -m validation.plate_exit_report RUN; docs/validation.md, "Water exit of a plate").
# This is the deck's suction stage without a wave: the water that leaves a wetted face.
case:
  name: plate_exit
  description: flat plate (2a = 0.4 m) pulled up from a water surface, suction by added mass
  end_time: 0.12           # s; the plate rises 0.033 m = 0.17 a
  reference_depth: 0.4     # m, the water depth D
resolution:
  h_over_dx: 40            # a / dx = 20
physics:
  gravity: [0.0, -9.81]
  u_ref: 5.0               # m/s: c_w = 50 m/s, the depth's acoustic period 4 D / c_w = 32 ms
fluid:
  - {name: water, box: [0.0, 0.0, 1.6, 0.4], pressure: hydrostatic}
walls:
  - {name: tank, type: tank, box: [0.0, 0.0, 1.6, 0.8]}
  - name: plate
    type: rectangle
    box: [0.6, 0.4, 1.0, 0.5]
    force: true
    # d(t) = A (1 - cos(2 pi t / T)): at rest at t = 0, acceleration A (2 pi / T)^2 = 5 m/s^2
    motion: {type: sine, amplitude: [0.0, 0.081057], period: 0.8, phase: -1.5707963267948966}
probes:
  pressure:
    - {name: centre, position: [0.8, 0.4]}
    - {name: half, position: [0.7, 0.4]}     # x = a / 2 from the centre
output:
  snapshot_interval: 0.02
  probe_interval: 0.001
  checkpoint_interval: 0.0
