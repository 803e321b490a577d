# The H = 0.70 m freak wave tuned in this SPH flume at H/dx = 25 (the default resolution): the
# flume of focused_h070.yaml with its focused group moved and scaled so that SPH reproduces what
# the paper measured, the WG3 (x = 11.104 m) crest near 0.19 m and the plunge on the deck near
# t = 18.7 s. The platform cases h070, h070_hb07785 and h070_hb07985 are driven by this record.
# Why: the group of focused_h070.yaml, tuned by linear theory (a second-order WG3 crest of
# 0.19 m, focus at the paper's theoretical x = 12.45 m), loses its focusing crest in SPH at
# H/dx = 25: WG3 0.121 m one wave early (16.2 s) and no water on the deck. With 8 times less
# artificial viscosity it still peaks one wave early: amplitude dispersion of a steep group.
# Measured here at H/dx = 25 (validation/results/deck_clearance_h25.md): WG3 crest 0.173 m @
# 18.02 s without the deck, deck-front crest 0.179 m @ 18.83 s, slam on the h070 deck at
# 18.63 s. A shift of focus_time shifts the whole record in time. At higher resolution (less
# dissipation) this group is steeper than the paper's wave. Regenerate the CSV with
#   python -m taichi_sph.wavemaker configs/focused_h070_sph.yaml --source focused --dt 0.01 \
#       --end-time 24 --out configs/focused_h070_sph_paddle.csv
extends: focused_h070.yaml
case:
  name: focused_h070_sph
wavemaker:
  file: focused_h070_sph_paddle.csv
  focused:                  # the rest as in focused_h070.yaml (JONSWAP, 0.35-1.0 Hz, 40 components)
    focus_x: 14.0           # m, 1.55 m downstream of the paper's theoretical focus (12.45 m)
    focus_time: 21.24       # s, tuned in SPH: impact on the deck near t = 18.7 s
    crest: 0.2179           # m, 1.36 x the linear tuning's: WG3 crest 0.173 m in SPH (paper 0.19 m)
