# DAgger: round i >= 1 flies the mixture beta_i * teacher + (1 - beta_i) * student (per vehicle and step),
# beta_i = beta0 * decay^(i-1); the teacher labels every record; the student refits on the aggregate.
name: dagger
rounds: 6
beta0: 0.5
decay: 0.5
steps_per_round: 200         # control steps per round (x student.collect.num_envs vehicles)
epochs: 30                   # passes over the aggregate after each round (and after round 0)
batch_size: 512
lr: 1.0e-3
weight_decay: 0.0
validate_runs: 32            # after each fit the student flies 32 episodes alone; the best round is kept (0: last)
