# @package _global_
run_name: _stable_ppo   # a building block: each Table I experiment that includes it sets its own
# Stabilised PPO and multi-case settings for the Table I teachers (docs/results.md, "Training that holds still", has the measurement):
# - twice the batch (2048 envs x 32 steps) at 3 epochs instead of 5: the update costs what it did per
#   iteration while each gradient sees twice the samples (pafl-bench --only train);
# - train.anneal: the adaptive schedule's KL target shrinks 0.01 -> 0.002 and the entropy bonus 0.005 -> 0
#   over training, so late updates are small and neighbouring checkpoints fly alike;
# - the action std is capped at 1.0 (algo.actor.distribution_cfg.std_range): actions are clipped to [-1, 1],
#   so noise beyond that costs the return nothing while the entropy bonus pays for it; the Racing MW teachers
#   trained without a cap ended with std 3.9-13.1 (assets/racing_mw_teacher/model_2650.pt), i.e. the stochastic
#   policy that training measured flew saturated bang-bang noise, unlike the deterministic mean evaluated;
# - value bootstrapping on time-outs (the env's time_outs, rsl-rl's PPO) and observation normalisation stay on;
# - deterministic validation (20 flights per case) at every checkpoint, every 25 iterations: Eval/* curves and
#   validation.json, from which the spread of the last 5 checkpoints is read;
# - train.stop_when: training ends by itself once 5 validated checkpoints in a row fly >= 95 %, the newest on
#   every case (Table I's bar), so the wall time to the bar is one command (<run dir>/stopped.json).
num_envs: 2048
# multi-case teachers observe in their case's start frame (origin at the case start, x along its start yaw): every
# straight case begins as the same task. In the world frame the first Columns runs flew only case 3 after 225
# iterations, in the body frame only case 1 after 260 (the others passing 0.6-0.9 m beside the goal); they also
# draw the cases that fail more often more often
env:
  obs_frame: case
  case_sampler: {name: balanced}
algo:
  save_interval: 25
  actor:
    distribution_cfg: {std_range: [1.0e-3, 1.0]}
  algorithm: {num_learning_epochs: 3, num_mini_batches: 4}
train:
  validate_runs: 20
  anneal: {desired_kl: 0.002, entropy_coef: 0.0}
  stop_when: {success: 0.95, checkpoints: 5}
