# Racing MW: as pa.yaml with k_pa = 0.1 (the paper, Sec. III).
defaults:
  - pa
  - _self_
terms:
  perception_aware: {weight: 0.1}
  # s(p) as a fraction of the 80 m track: in metres, 0.01 s(p) reaches 0.8 per step, and hovering
  # far along the track then pays more than finishing it (docs/rewards.md).
  reached_distance: {weight: 0.01, params: {dmax: 0.5, normalized: true}}
