# @package _global_
# The second stage of racing_mw_nopa_miss.yaml: racing_mw_teacher_focus_fast's minimum-time reward (s(p)'s
# reached-distance term off, a cost per second of flight, the annealing restarted, the focused starts kept) with
# r_pa off and the miss still priced, stopped once both bars hold (the time bar in the rule). Pass
# train.resume=<stage 1 checkpoint or run dir> (default: seed 1's first stage). The time cost is -3.0 per second,
# not the PA stage's -1.5: the PA teacher's r_pa penalty adds about 1.5 per second more (docs/rewards.md, the
# `time` row). 150 iterations, then run once more from its run dir (train.max_iterations=400: the annealing
# restarted, the rule with the time bar): from seed 1's stage 1 at 400, 1.54 -> 1.43 x PMM at 549, then both bars at
# 775; the three commands took 29 min 17 s alone (assets/seeds/racing_mw_nopa_miss_s1/short). With 300 iterations
# here (train.max_iterations=300) the same chain needed 825 (31 min 29 s; docs/results.md, "Racing MW k_pa = 0 from
# scratch").
defaults:
  - racing_mw_teacher_focus_fast
  - _self_
run_name: racing_mw_nopa_miss_fast
seed: 1
train:
  resume: assets/seeds/racing_mw_nopa_miss_s1/stage1/model_400.pt  # seed 1's first stage
  max_iterations: 150
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
    missed_waypoint: {weight: -5.0}
    time: {weight: -3.0}
