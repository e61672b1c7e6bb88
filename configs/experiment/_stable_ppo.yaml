# @package _global_
# Stabilised PPO and multi-case settings for the Table I teachers, which list it after _stable_updates.yaml (the
# update-size settings: std cap, annealed KL target and entropy bonus, validation at every checkpoint, the stopping
# rule; docs/findings.md, "The std cap"):
# - twice the batch (2048 envs x 32 steps) at 3 epochs instead of 5: the update costs what it did per
#   iteration while each gradient sees twice the samples (pafl-bench --only train);
# - value bootstrapping on time-outs (the env's time_outs, rsl-rl's PPO) and observation normalisation stay on.
run_name: _stable_ppo   # a building block: each Table I experiment that includes it sets its own
num_envs: 2048
# multi-case teachers observe in their case's start frame (origin at the case start, x along its start yaw): every
# straight case begins as the same task. In the world frame the first Columns runs flew only case 3 after 225
# iterations, in the body frame only case 1 after 260 (the others passing 0.6-0.9 m beside the goal); they also
# draw the cases that fail more often more often
env:
  obs_frame: case
  case_sampler: {name: balanced}
algo:
  algorithm: {num_learning_epochs: 3, num_mini_batches: 4}
