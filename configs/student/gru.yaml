# The recurrent vision student (the paper's stated future work): [normalised z, chosen state parts] -> GRU -> MLP
# -> the teacher's 4 actions; its hidden state is carried between control steps and zeroed at each episode start.
# Same teacher, frames and distillers as `student: mlp` (pafl.vision.recurrent; docs/vision.md).
name: gru
teacher: assets/demo/columns_teacher/model_500.pt   # PPO checkpoint that labels actions (its config.yaml beside it)
hidden_dims: [128]           # the MLP head after the GRU
activation: elu
inputs: [velocity, rotation]  # state parts beside z, as student=mlp
rnn_hidden_dim: 64           # size of the GRU's hidden state h (exported as an explicit input/output)
rnn_num_layers: 1
train_window: 32             # control steps per truncated-BPTT window while distilling (h carried across windows)
collect:                     # the teacher-flown frames (autoencoder data, distillation round 0)
  num_envs: 64               # vehicles flown at once (also each DAgger round's)
  steps: 300                 # control steps (50 Hz); records = num_envs x steps
  start_spread: null         # m, null: env.start_spread; wider starts show the student more states
  action_noise: 0.0          # std of Gaussian noise added to the teacher's flown action (labels stay clean; DART)
from_run: null               # a pafl-vision run dir: distil from its frames (all rounds) and autoencoder, copied
                             # (same world, drone, camera, encoder, teacher); null: collect and train them here
init_checkpoint: null        # a saved student (model_<k>.pt) of the same kind and shape to start from; null: fresh
threads: 1                   # torch threads while training (1: no oversubscription on a shared CPU)
