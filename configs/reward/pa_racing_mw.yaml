# Racing MW: as pa.yaml with k_pa = 0.1 (the paper, Sec. III).
defaults:
  - pa
  - _self_
terms:
  perception_aware: {weight: 0.1}
