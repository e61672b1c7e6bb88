# @package _global_
run_name: _stable_updates   # a building block of the Table I teachers and the Racing MW recipes; each sets its own
# The update-size half of the stabilised PPO settings (docs/findings.md, "The std cap"), for any
# batch size and observation frame, so that a run trained on other settings can be trained on with it:
# - the action std is capped at 1.0 (algo.actor.distribution_cfg.std_range): actions are clipped to [-1, 1],
#   so noise beyond that costs the return nothing while the entropy bonus pays for it; the Racing MW teachers
#   trained without a cap ended with std 3.9-13.1 (assets/racing_mw_teacher/model_2650.pt, in git history: docs/assets.md), i.e. the stochastic
#   policy that training measured flew saturated bang-bang noise, unlike the deterministic mean evaluated;
# - train.anneal: the adaptive schedule's KL target shrinks 0.01 -> 0.002 and the entropy bonus 0.005 -> 0
#   over training, so late updates are small and neighbouring checkpoints fly alike;
# - deterministic validation (20 flights per case) at every checkpoint, every 25 iterations: Eval/* curves and
#   validation.json, from which the spread of the last 5 checkpoints is read;
# - train.stop_when: training ends by itself once 5 validated checkpoints in a row fly >= 95 %, the newest on
#   every case (Table I's bar), so the wall time to the bar is one command (<run dir>/stopped.json).
algo:
  save_interval: 25
  actor:
    distribution_cfg: {std_range: [1.0e-3, 1.0]}
train:
  validate_runs: 20
  anneal: {desired_kl: 0.002, entropy_coef: 0.0}
  stop_when: {success: 0.95, checkpoints: 5}
