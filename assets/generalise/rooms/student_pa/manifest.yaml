# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_pa
recipe: rooms/student_pa
trained_by: pafl-vision recipe=rooms/student_pa
commit: d7ab206
was: runs/recipe/rooms/student_pa/distill
checkpoint: model_9.pt
sha256: 17e788a06f9b9938275f47ce64d3dbc32b01aa0700162af0a81acef8f30f9eb6
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.5078
  wilson_95:
  - 0.4469
  - 0.5685
  time_mean_s: 2.206
  time_over_pmm: 2.863
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.615
