# The example plugin's layout family as a drawn world: world=drawn_slalom (docs/worlds.md, "Adding a family").
name: drawn
family: {name: slalom, fences: 4, gap: 1.4}
splits: {train: [0, 256], val: [100000, 50], test: [200000, 100]}
split: train
max_redraws: 20
path: {}
