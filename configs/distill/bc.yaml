# Behaviour cloning on teacher rollouts (the teacher-flown frames only).
name: bc
epochs: 30
batch_size: 512
lr: 1.0e-3
weight_decay: 0.0
extra_steps: 0               # further teacher-flown control steps collected before fitting
