# @package _global_
# Office's door routes (a building block of the Office recipes): cases 0, 1 and 3 guided through chosen doorways
# (door centres at z 1.3 m), the routes the bound through the doorways finds fastest (pafl-paths world=office
# --doorways); case 2 keeps the roadmap's path.
defaults:
  - override /world: office
run_name: _office_routes   # a building block of the Office recipes; each sets its own
path:
  per_case:
    0: {via: [[-3.0, -5.4, 1.3], [1.1, 2.0, 1.3]]}                     # D1, D3
    1: {via: [[-3.0, 4.7, 1.3], [1.1, 2.0, 1.3], [4.0, -2.85, 1.3]]}   # D2, D3, D5
    3: {via: [[-3.0, -5.4, 1.3], [4.0, -2.85, 1.3]]}                   # D1, D5
