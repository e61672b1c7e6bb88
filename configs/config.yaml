# Root of every pafl experiment. Pick a group option with `group=option`, set a value with
# `key=value`, pick an experiment with `experiment=<name>` (configs/experiment/*.yaml).
defaults:
  - path: prm              # before world: a world file may tune its planner (office doors)
  - world: columns
  - quad: planner
  - dynamics: analytic
  - reward: pa
  - curriculum: none
  - algo: ppo
  - logger: wandb
  - transfer: none         # evaluation perturbations (delay, mismatch, noise)
  - guard: none            # safety guard during evaluation
  - sensor: none           # depth camera (only runs that need images)
  - encoder: none          # image encoder of the vision student
  - distill: none          # teacher -> student distillation
  - student: none          # vision student and its teacher (student: mlp for pafl-vision)
  - policy: null           # a non-learned policy flown instead of a checkpoint (policy=classical; docs/classical.md)
  - _self_
  - experiment: null

run_name: default        # run directories: runs/<run_name>/<timestamp>
seed: 0                  # seeds torch and the env generator (the planner has its own path.seed)
device: cpu              # cpu, or cuda where present
num_envs: 1024           # vehicles flown in parallel during training

env:
  case: 0                # index of the world's start/goal case trained on (the single-case form)
  cases: null            # "all" or a list of case indices: each reset draws one (one policy flies all);
                         # null: fly env.case only
  obs_frame: world        # frame of the teacher's observation: world; body (velocity and relative vectors by R^T);
                          # case (the case start's frame: origin at its start, x along its yaw; cases look alike)
  observation: {name: state}  # the teacher's observation set (pafl.env.observations): state (the 35 above, in
                              # obs_frame), or perceive (no world position: body-frame path vectors and a ring of
                              # ranges to the obstacles: {name: perceive, azimuths: 16, elevations_deg: [-25, 0, 25],
                              # max_range: 5.0}; azimuth_span_deg < 360: a forward fan, not all round)
  action: {name: ctbr}   # how the policy's body rates reach the vehicle (pafl.env.actions): ctbr (as commanded), or
                         # yaw_to_velocity (yaw hard-wired to the direction of flight: {gain: 4.0, min_speed: 0.5})
  case_sampler: {name: uniform}  # how a multi-case env draws cases: uniform, or balanced (more of the failing)
  start_spread: 0.25     # m, starts drawn uniformly in a cube of this half-width around the case start
  clearance: 0.15        # m, contact distance from an obstacle surface (ends the episode)
  episode_time_s: null   # s, null takes the world's episode_time_s
  action_repeat_prob: 0.0  # per env and step, chance the previous applied action is applied again instead of
                           # the new one (one-step delay randomisation; FlightBench: 0.5); 0: never
  miss_margin: 1.0       # m of guiding path: progress this far past an unreached waypoint ends the episode
                         # (missed_waypoint); null: never (the vehicle may turn back for it)
  gamma:                 # γ(t): farthest collision-free point on the path
    clearance: 0.15
    start: 0.25
    step: 0.2
    max_dist: 4.5

train:
  max_iterations: 1500   # PPO iterations (each num_envs x algo.num_steps_per_env env steps)
  resume: null           # path of a checkpoint (model_<it>.pt) or run dir to continue from
  resume_state: true     # the resumed checkpoint's curriculum and case-sampler state too; false: they start fresh
                         # (training a policy on with new guiding paths: path starts at the curriculum's first share)
  init_at_random_ep_len: false
  select_from: null      # iteration: after training, fly every saved checkpoint from it on (and the newest) on
                         # validation starts (seed + 5000, eval.runs_per_case per case) and keep the best
                         # (<run dir>/selection.json; pafl-eval/pafl-ablation then take it); null: the newest
  validate_runs: 20      # at every saved checkpoint fly the deterministic policy this many times per evaluated
                         # case on validation starts (seed + 5000): Eval/* in the logs, <run dir>/validation.json;
                         # 0: off
  anneal: null           # {desired_kl: 0.002, entropy_coef: 0.0, iterations: null}: shrink PPO's KL target
                         # geometrically and the entropy bonus linearly over `iterations` (null: max_iterations)
                         # from iteration 0; restart: true counts them from the iteration a resumed run starts at
  stop_when: null        # {success: 0.95, checkpoints: 5}: stop once the last `checkpoints` validations reach
                         # `success` overall, the newest on every case (<run dir>/stopped.json: iteration,
                         # wall_s); with time_over_pmm: 1.25 the newest must also fly each case in <= 1.25 x
                         # its PMM bound (mean over its successful validation flights); null: train on
  evaluate: false        # evaluate the last (or selected) checkpoint after training (eval.* settings, <run dir>/eval)
  label: teacher         # policy label in evaluation tables (null, as older runs saved it: the run_name)

eval:
  runs_per_case: 20      # episodes per case from starts drawn uniformly around the case start
  cases: all             # "all" or a list of case indices
  out_dir: null          # where pafl-eval writes results; null: <run dir>/eval (train.evaluate: always there)
  plots: true
  paper: teacher_pa      # which policy of the paper's Tables I/III the table quotes: teacher_pa, state_nonpa,
                         # student_pa, student_nonpa (Racing MW only: Table III's non-PA vision row)
  start: null            # null: from around the case start; {fraction: f, speed: v}: every flight from the point
                         # f of the guiding path's length, facing along it, at v m/s along it (a diagnosis)

hydra:
  run:
    dir: runs/${run_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: runs/multirun/${run_name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [experiment, train.max_iterations]
