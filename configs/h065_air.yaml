# The paper's two-phase slamming case (paper §5.2.1; numerics §13): h065.yaml, single phase up to
# air.start_time, then air in a window around the deck, so the pocket the crest traps under the
# deck cushions the impact and escapes. Reproduces (against the paper): the compression and
# re-impact peaks on FP1, the suction on BP1 after the water has left, F_y lift then suction.
# Branch it from a single-phase h065 run that reached start_time (simulate --branch-from): the
# two runs then meet the same wave. The air phase sets dt (c_air = 340 m/s): the two-phase part
# costs about 14 times the single-phase steps per second of flow.
extends: h065.yaml
case:
  name: h065_air
  description: h065 with air around the deck from 18.2 s (the slam is at about 18.46 s)
  end_time: 19.6            # s: through the suction stage (the air's steps cost 14 times more)
air:
  region: window
  window: [12.2, 0.5, 13.8, 1.1]   # m: 0.56 m ahead of the deck's front face to 0.54 m behind it
  start_time: 18.2                 # s: before the crest reaches the deck
output:
  probe_interval: 0.001     # s: the compression and re-impact peaks are ~36 ms apart
