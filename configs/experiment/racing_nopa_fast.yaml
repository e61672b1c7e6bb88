# @package _global_
# Table I's Racing k_pa = 0 teacher trained on for minimum time: from the shipped racing_nopa (model_200), s(p) off
# (k_s = 0), a cost per second of flight (the `time` term; the PA teachers' penalty-form r_pa costs about as much
# per step) and the annealing restarted (train.anneal.restart: from the algorithm's KL target and entropy bonus
# again, over these 250 iterations; resumed without it, a run goes on at the schedule's end, KL target 0.002 and no
# entropy bonus). pafl-table1 --train runs it as racing_nopa's last stage. Shipped as assets/racing_nopa_restart
# (Table I's row). Before the time cost and the restart this file gave assets/racing_nopa_fast (case 0 at 1.251 x
# its PMM bound). docs/results.md, "Flight time: the annealing restarted".
defaults:
  - racing_nopa
  - _self_
run_name: racing_nopa_fast
train:
  resume: assets/racing_nopa/model_200.pt
  max_iterations: 250
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
