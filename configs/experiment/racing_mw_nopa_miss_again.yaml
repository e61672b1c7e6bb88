# @package _global_
# The third stage of the Racing MW k_pa = 0 row (Table I's state_nonpa): racing_mw_nopa_miss_fast once more, from
# its run's checkpoint, the annealing restarted again, up to 400 iterations and stopped once both bars hold (the time
# bar in the rule). The row's chain is racing_mw_nopa_miss (seed 1, first validated checkpoint at >= 95 %: 400),
# racing_mw_nopa_miss_fast (150 iterations: 549), this (775): 29 min 17 s alone on one thread
# (assets/seeds/racing_mw_nopa_miss_s1/short; docs/results.md, "Racing MW k_pa = 0 from scratch"). Default resume:
# that chain's second stage; pass train.resume=<run dir or checkpoint> to chain a fresh one (pafl-table1 --train does).
defaults:
  - racing_mw_nopa_miss_fast
  - _self_
run_name: racing_mw_nopa_miss_again
train:
  resume: assets/seeds/racing_mw_nopa_miss_s1/short/stage2/model_549.pt
  max_iterations: 400
