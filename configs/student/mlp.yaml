# The vision student: MLP on [normalised z, normalised v, R(q)] -> the teacher's 4 actions (CTBR).
name: mlp
teacher: assets/demo/columns_teacher/model_500.pt   # PPO checkpoint that labels actions (its config.yaml beside it)
hidden_dims: [256, 256]
activation: elu
inputs: [velocity, rotation]  # state parts beside z: the paper's v, R(q); add body_rates (gyro), last_action
collect:                     # the teacher-flown frames (autoencoder data, distillation round 0)
  num_envs: 64               # vehicles flown at once (also each DAgger round's)
  steps: 300                 # control steps (50 Hz); records = num_envs x steps
  start_spread: null         # m, null: env.start_spread; wider starts show the student more states
  action_noise: 0.0          # std of Gaussian noise added to the teacher's flown action (labels stay clean; DART)
from_run: null               # a pafl-vision run dir: distil from its frames (all rounds) and autoencoder, copied
                             # (same world, drone, camera, encoder, teacher); null: collect and train them here
init_checkpoint: null        # a saved student (model_<k>.pt) of the same kind and shape to start from; null: fresh
threads: 1                   # torch threads while training (1: no oversubscription on a shared CPU, ~3-20x faster here)
