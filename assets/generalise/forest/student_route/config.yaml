path:
  clearance: 0.45
  samples: 300
  neighbours: 14
  ellipse_ratio: 1.3
  max_ratio: 1.05
  alternatives: 6
  attempts: 5
  minor_margin: 1.0
  shorten_spacing: 0.2
  shorten_rounds: 3
  seed: 0
  via: []
  per_case: null
world:
  name: drawn
  family:
    name: columns_forest
    half_size: 10.0
    height: 2.8
    density:
    - 0.2
    - 0.3
    radius:
    - 0.08
    - 0.14
    cases: 2
    case_length:
    - 12.0
    - 18.0
    case_z:
    - 1.1
    - 1.5
    keep_out: 0.8
  splits:
    train:
    - 0
    - 512
    val:
    - 100000
    - 100
    test:
    - 200000
    - 128
  split: train
  max_redraws: 20
  path: {}
  route_around: structure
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
  name: none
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
transfer:
  action_delay_s: 0.0
  obs_delay_s: 0.0
  mass_scale: 1.0
  thrust_scale: 1.0
  state_noise:
    pos: 0.0
    vel: 0.0
    att: 0.0
    omega: 0.0
guard:
  name: none
sensor:
  name: depth
  backend: auto
  camera:
    width: 64
    height: 48
    vfov_deg: 70.0
    max_range: 10.0
    mount_pos:
    - 0.0
    - 0.0
    - 0.0
    mount_pitch_deg: 15.0
    noise_k: 0.0
    dropout: 0.0
encoder:
  name: paper_ae
  latent_dim: 64
  channels:
  - 16
  - 32
  - 32
  kernels:
  - 5
  - 3
  - 3
  decoder_hidden:
  - 256
  - 512
  train:
    epochs: 8
    batch_size: 256
    lr: 0.001
    val_fraction: 0.1
distill:
  name: dagger
  rounds: 9
  beta0: 0.5
  decay: 0.5
  steps_per_round: 200
  epochs: 15
  batch_size: 512
  lr: 0.001
  weight_decay: 0.0
  lr_schedule: cosine
  min_lr_ratio: 0.05
  holdout: 0.1
  patience: 0
  refit: warm
  validate_runs: 200
student:
  name: mlp
  teacher: assets/generalise/forest/teacher_route/model_500.pt
  hidden_dims:
  - 256
  - 256
  activation: elu
  inputs:
  - velocity
  - rotation
  - body_rates
  - last_action
  - next_target
  - route
  collect:
    num_envs: 256
    steps: 300
    start_spread: null
    action_noise: 0.0
  from_run: null
  init_checkpoint: null
  threads: 1
run_name: forest_student_route_distill
seed: 0
device: cpu
num_envs: 1024
env:
  case: 0
  cases: all
  obs_frame: case
  observation:
    name: perceive
    azimuths: 64
    elevations_deg:
    - 0.0
    max_range: 5.0
    azimuth_span_deg: 86
  action:
    name: ctbr
  case_sampler:
    name: uniform
  start_spread: 0.25
  clearance: 0.15
  episode_time_s: null
  action_repeat_prob: 0.0
  miss_margin: 1.0
  gamma:
    clearance: 0.15
    start: 0.25
    step: 0.2
    max_dist: 4.5
train:
  max_iterations: 1500
  resume: null
  resume_state: true
  init_at_random_ep_len: false
  select_from: null
  validate_runs: 20
  anneal: null
  stop_when: null
  evaluate: false
  label: teacher
eval:
  runs_per_case: 1
  cases: all
  out_dir: null
  plots: true
  paper: student_pa
  start: null
