# @package _global_
# The Columns teacher trained with one-step delay randomisation: each step, each env applies its previous
# action instead of the new one with probability 0.5 (FlightBench's reading of the LMT/LPA training), so
# that the 20 ms action delay of transfer=hitl (docs/transfer.md) is something it has flown before.
defaults:
  - columns_case0_teacher
run_name: columns_teacher_robust
env:
  action_repeat_prob: 0.5
