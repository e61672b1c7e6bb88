# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: forest
policy: student_route
recipe: forest/student_route
trained_by: pafl-vision recipe=forest/student_route
commit: d13e2d2
was: runs/recipe/forest/student_route/distill
checkpoint: model_9.pt
sha256: 5fcb795cdcc3b3596545a63fc58247a64aa48e5a4ff8d0e6dc650430fbdeafd4
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8359
  wilson_95:
  - 0.7857
  - 0.8763
  time_mean_s: 2.385
  time_over_pmm: 2.516
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.8
