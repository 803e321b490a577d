# Dam break against a vertical wall with the air around it (Buchner 2002 had air; numerics §13):
# dambreak_buchner.yaml plus air in the lower 2 H of the tank from the start. Reproduces the
# experiment's P1 and P2 with the air the water displaces and traps; compared side by side with
# the single-phase run (python -m validation.dambreak_air_report). The air sets dt (c_g-w =
# 604 m/s here): about 12 times the single-phase steps, with 4 times the particles.
# Status (docs/validation.md, "Water and air"): at H/dx = 40 the run goes through the impact to
# t sqrt(g/H) = 7 with P1 and P2 as in single phase or nearer the experiment; P1's raw minimum
# is -18 kPa at first contact (-139 kPa with the default surface_tension: release)
# (validation/results/dambreak_air_40.md).
extends: dambreak_buchner.yaml
case:
  name: dambreak_buchner_air
  description: Buchner's dam break with air up to 1.2 m (2 H); above it the water's free surface
air:
  region: window
  window: [0.0, 0.0, 3.2196, 1.2]   # m: the tank's lower 2 H (the run-up jet rises above it)
  start_time: 0.0
scheme:
  surface_tension: interface   # water beside air holds no more tension than the air (numerics §13)
