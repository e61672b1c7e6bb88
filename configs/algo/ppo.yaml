# rsl-rl OnPolicyRunner + PPO (rsl-rl-lib 5.5.1 keys). The teacher is the paper's 2-layer MLP.
num_steps_per_env: 32
save_interval: 50
obs_groups: {actor: [teacher], critic: [teacher]}
algorithm:
  class_name: PPO
  learning_rate: 3.0e-4
  num_learning_epochs: 5
  num_mini_batches: 4
  schedule: adaptive
  desired_kl: 0.01
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  entropy_coef: 0.005
  value_loss_coef: 1.0
  max_grad_norm: 1.0
actor:
  class_name: MLPModel
  hidden_dims: [128, 128]
  activation: elu
  obs_normalization: true
  distribution_cfg: {class_name: GaussianDistribution, init_std: 0.5, std_type: scalar}
critic:
  class_name: MLPModel
  hidden_dims: [128, 128]
  activation: elu
  obs_normalization: true
