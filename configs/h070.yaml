# The main job: freak-wave slamming and suction on the fixed platform deck as the paper models
# it (paper §2, §5.2; numerics §10, §13). Still-water depth 0.70 m, deck bottom H_b = 0.7485 m:
# h070_single.yaml (the flume, deck, sensors, forces, green water), single phase up to
# air.start_time, then air in a window around the deck, so the pocket the plunging crest traps
# cushions the slam and escapes, and the suction after it is felt through the air.
# Reproduces (against the paper): the slam and its lift, F_y's change to suction (paper: 18.92 s,
# 0.22 s after the plunge), BP1 suction, green water V_G (paper 0.022 m^3/m).
# The air sets dt (c_air = 340 m/s): the two-phase part costs about 14 times the single-phase
# steps per second of flow. Wall time at the default H/dx = 25 on 2 cores: README.
extends: h070_single.yaml
case:
  name: h070
  description: h070_single with air around the deck from 18.35 s (the slam is at about 18.63 s)
  end_time: 19.6            # s: through the suction stage (sign change ~18.9 s, suction to ~19.5 s)
air:
  region: window
  window: [12.2, 0.5, 13.8, 1.1]   # m: 0.56 m ahead of the deck's front face to 0.54 m behind it
  start_time: 18.35                # s: before the crest reaches the deck
output:
  probe_interval: 0.001     # s: the compression and re-impact peaks are ~36 ms apart
