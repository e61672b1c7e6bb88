# @package _global_
# The whole vision pipeline at toy budgets (seconds), run by `make test` (tests/vision/test_pipeline.py).
defaults:
  - columns_student
run_name: vision_smoke
student:
  hidden_dims: [32, 32]
  collect: {num_envs: 8, steps: 30}
encoder:
  latent_dim: 16
  channels: [4, 8, 8]
  decoder_hidden: [32, 64]
  train: {epochs: 1, batch_size: 64}
distill: {rounds: 1, steps_per_round: 10, epochs: 2, batch_size: 64, validate_runs: 2}
eval: {runs_per_case: 2, plots: false}
