# @package _global_
# A teacher that perceives, on drawn worlds (issue "Perceive, don't memorise"): every env flies a layout drawn
# from the training seeds of world.splits at every reset (world=drawn_forest, or world=drawn_rooms), observes no
# world position but the body-frame path vectors, γ(t) and a ring of 48 ranges to the obstacles
# (env.observation=perceive, pafl.env.observations), and validates on the val layouts. Its recipes
# (configs/recipe/forest/*.yaml, configs/recipe/rooms/*.yaml) train it in two stages; k_pa = 0 is the override
# reward.terms.perception_aware.weight=0.
defaults:
  - override /world: drawn_forest
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
  - _self_
run_name: drawn_teacher
seed: 0
num_envs: 2048                    # x 32 steps per PPO iteration
env:
  cases: all                      # every (layout, case) pair of the bank: a new layout at every reset
  obs_frame: case                 # (read by the state observation only)
  case_sampler: {name: uniform}
  observation: {name: perceive, azimuths: 16, elevations_deg: [-25.0, 0.0, 25.0], max_range: 5.0}
curriculum: {speed: 12.0}         # path starts already moving along the path (as the Columns teachers)
algo:
  save_interval: 50
  algorithm: {num_learning_epochs: 3, num_mini_batches: 4}
train:
  max_iterations: 2500
  validate_runs: 1                # each val layout's cases once: 100 layouts x 2 cases per validation
  stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.3}
