# DAgger: round i >= 1 flies the mixture beta_i * teacher + (1 - beta_i) * student (per vehicle and step),
# beta_i = beta0 * decay^(i-1); the teacher labels every record; the student refits on the aggregate of all rounds.
name: dagger
rounds: 6
beta0: 0.5
decay: 0.5
steps_per_round: 200         # control steps per round (x student.collect.num_envs vehicles)
# the fit after each round (and after round 0), on the aggregate:
epochs: 30                   # passes over the training records
batch_size: 512              # records per step (an MLP student; a recurrent one steps per student.train_window)
lr: 1.0e-3                   # Adam's, fresh each round
weight_decay: 0.0
lr_schedule: cosine          # cosine: lr decays to min_lr_ratio * lr over each fit; constant: no decay
min_lr_ratio: 0.05
holdout: 0.1                 # share of each round's vehicles (whole flights) held out; the best epoch on their loss is kept
patience: 0                  # stop a fit after this many epochs without a better held-out loss (0: every epoch)
refit: warm                  # warm: each fit starts from the last round's weights; scratch: re-initialised each round
validate_runs: 64            # after each fit the student flies 64 episodes alone, the same starts every round;
                             # the best round is kept (0: the last)
