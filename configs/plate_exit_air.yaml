# The water exit of configs/plate_exit.yaml with air above the water (numerics §13): the same
# plate pulled up at 5 m/s^2, air in a window over the whole tank from t = 0. Shows how much of a
# wetted face's suction the two-phase scheme keeps: 0.79 of linear potential flow's over the first
# 64 ms at a/dx = 20 (single phase 1.05), lost sooner after it (docs/validation.md, "Water exit of
# a plate"). The air sets dt (c_air = 340 m/s): about 12 times the single-phase steps.
#   python -m validation.plate_exit RUN
extends: plate_exit.yaml
case:
  name: plate_exit_air
  description: plate_exit with air above the water
air:
  region: window
  window: [0.0, 0.4, 1.6, 0.8]     # m: the tank above the still water
  start_time: 0.0
