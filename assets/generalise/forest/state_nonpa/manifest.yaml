# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: forest
policy: state_nonpa
recipe: forest/state_nonpa
trained_by: pafl-train recipe=forest/state_nonpa
commit: 7054297
was: runs/recipe/forest/state_nonpa/fast
checkpoint: model_837.pt
sha256: 03f113c9f02ea80e1d49b7d9be4a829cd5d9e27a84e8cd49f6e6605d73820e76
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8633
  wilson_95:
  - 0.8158
  - 0.9
  time_mean_s: 1.403
  time_over_pmm: 1.483
  validation:
    source: validation.json
    split: val
