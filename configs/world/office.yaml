# @package _global_
# Office STAND-IN (the paper's map is not public): four rooms, doors of 1.0-1.4 m, furniture.
world:
  name: map
  file: office
path:
  clearance: 0.35   # doors of 1.0 m leave no room for the default 0.45 m
