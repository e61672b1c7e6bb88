# @package _global_
# Columns PA teacher in one stage, on guiding paths chosen per case by their collision-free plan time
# (`pafl-paths world=columns --set "" --set "samples=1200"`, docs/results.md "Guiding paths chosen by their plan
# time"): cases 2 and 3 planned with 1200 PRM samples, whose routes plan 0.945 / 1.152 s against the default's
# 0.999 / 1.210 s (case 2's default route bends round a column in a zig-zag that every slow teacher followed);
# cases 0 and 1 keep the default's (1200 samples give case 0 a route no teacher learned in 275 iterations).
# Otherwise columns_teacher_speed (moving path starts), with the stopping rule reading the time bar too: both bars
# in one run (seeds 0 and 1 at iterations 200 and 175, every case <= 1.23 x its PMM bound).
defaults:
  - columns_teacher_speed
  - _self_
run_name: columns_teacher_paths
seed: 1
path:
  per_case: {2: {samples: 1200}, 3: {samples: 1200}}
train:
  stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
