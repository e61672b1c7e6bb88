# Seeded procedural forest of columns, for training variety and tests.
name: forest
seed: 0
num_columns: 60
half_size: 10.0
height: 2.8
