# Weights & Biases, offline by default (no account needed; `wandb sync <run dir>/wandb/offline-*` later).
type: wandb
project: pafl
mode: offline
