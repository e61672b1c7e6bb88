# @package _global_
# Uses the example plugin's reward term (plugins/pafl-example-plugin): a yaw-rate penalty.
defaults:
  - override /world: columns
run_name: plugin_demo
reward:
  terms:
    yaw_rate: {weight: -0.01, params: {deadband: 0.5}}
