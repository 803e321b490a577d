# The piston flume of piston_stroke.yaml with a step on the bed (0.4 m long, 0.12 m high, from
# x = 1.6 m) under the passing regular wave: walls that touch (step on floor) stay watertight.
extends: piston_stroke.yaml
case:
  name: bed_step
  end_time: 4.0
walls:
  - {name: flume, type: tank, box: [-0.3, 0.0, 4.5, 0.7]}
  - {name: piston, type: rectangle, box: [-0.1, 0.0, 0.0, 0.7], motion: {type: wavemaker}}
  - {name: step, type: rectangle, box: [1.6, 0.0, 2.0, 0.12], force: true}
output:
  diagnostics_interval: 0.05
