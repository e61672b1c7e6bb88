# @package _global_
# The shipped Racing MW PA teacher (assets/racing_mw_teacher, iteration 2650 of the old settings: std uncapped, constant
# KL target and entropy bonus) trained on with the stabilised settings of the other Table I teachers until the stopping
# rule holds: the std capped at 1.0 (its learned std was 3.9-13.1), the KL target 0.002 and no entropy bonus from the
# first iteration (train.anneal over 400 iterations, resumed at 2650: already at its end), a deterministic validation
# every 25 iterations. From scratch on these settings Racing MW never learned the track (assets/attempts/
# racing_mw_stable_ppo); resumed, it held 95-100 % from the first checkpoint on (docs/results.md, "Racing MW teachers
# that hold still"). Shipped as assets/racing_mw_teacher_stable.
defaults:
  - racing_mw_teacher
run_name: racing_mw_teacher_stable
algo:
  save_interval: 25
  actor:
    distribution_cfg: {std_range: [1.0e-3, 1.0]}
train:
  resume: assets/racing_mw_teacher/model_2650.pt
  max_iterations: 400
  anneal: {desired_kl: 0.002, entropy_coef: 0.0}
  stop_when: {success: 0.95, checkpoints: 5}
