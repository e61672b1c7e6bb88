# @package _global_
# experiment=altitude_hold: the Columns teacher with the plugin's reward option (reward=altitude_hold).
defaults:
  - override /world: columns
  - override /reward: altitude_hold
run_name: altitude_hold
