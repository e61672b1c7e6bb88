# Behaviour cloning on teacher rollouts (the teacher-flown frames only).
name: bc
epochs: 30
batch_size: 512
lr: 1.0e-3
weight_decay: 0.0
lr_schedule: cosine          # cosine: lr decays to min_lr_ratio * lr; constant: no decay
min_lr_ratio: 0.05
holdout: 0.1                 # share of the vehicles (whole flights) held out; the best epoch on their loss is kept
patience: 0                  # stop after this many epochs without a better held-out loss (0: every epoch)
extra_steps: 0               # further teacher-flown control steps collected before fitting
