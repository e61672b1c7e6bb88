# The shipped Columns teacher: iteration 500 of `make train` (pafl-train experiment=columns_teacher),
# trained on case 0 only, so the demo evaluates case 0. Resolved config of that run.
path:
  clearance: 0.45
  samples: 300
  neighbours: 14
  ellipse_ratio: 1.3
  max_ratio: 1.05
  alternatives: 6
  attempts: 5
  seed: 0
world:
  name: map
  file: columns
quad:
  name: planner
  mass: 0.85
  arm_length: 0.15
  inertia:
  - 0.001
  - 0.001
  - 0.0017
  thrust_min: 0.0
  thrust_max: 7.0
  torque_coeff: 0.05
  motor_tau: 0.033
  omega_max:
  - 10.0
  - 10.0
  - 4.0
  rate_gain:
  - 20.0
  - 20.0
  - 10.0
  drag: 0.1
dynamics:
  name: analytic
  dt: 0.02
  substeps: 4
reward:
  terms:
    progress:
      weight: 5.0
      params:
        dmax: 0.5
    reached_distance:
      weight: 0.01
      params:
        dmax: 0.5
    waypoint:
      weight: 5.5
    obstacle:
      weight: -0.5
      params:
        penalty: 10.0
    body_rate:
      weight: -0.02
    perception_aware:
      weight: 0.05
    success:
      weight: 30.0
curriculum:
  name: path_starts
  fraction: 0.5
  decay: 0.5
  min_fraction: 0.05
  success_to_advance: 0.7
  window: 2000
  max_progress: 0.9
algo:
  num_steps_per_env: 32
  save_interval: 50
  obs_groups:
    actor:
    - teacher
    critic:
    - teacher
  algorithm:
    class_name: PPO
    learning_rate: 0.0003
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
    hidden_dims:
    - 128
    - 128
    activation: elu
    obs_normalization: true
    distribution_cfg:
      class_name: GaussianDistribution
      init_std: 0.5
      std_type: scalar
  critic:
    class_name: MLPModel
    hidden_dims:
    - 128
    - 128
    activation: elu
    obs_normalization: true
logger:
  type: none
run_name: columns_v3
seed: 0
device: cpu
num_envs: 1024
env:
  case: 0
  start_spread: 0.25
  clearance: 0.15
  episode_time_s: null
  gamma:
    clearance: 0.15
    start: 0.25
    step: 0.2
    max_dist: 4.5
train:
  max_iterations: 501
  resume: null
  init_at_random_ep_len: false
  evaluate: false
  label: null
eval:
  runs_per_case: 20
  cases:
  - 0
  out_dir: null
  plots: true
