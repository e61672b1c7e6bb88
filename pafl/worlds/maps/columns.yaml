# pafl world map "columns": one self-contained world; provenance of geometry and cases is in description.
name: columns
description: >-
  Columns world: 101 vertical cylinders (radius 0.10 m, height 2.8 m) scattered over x, y in [-10, 10] m between
  a floor plate (z 0-0.1 m) and a roof plate (z 2.7-2.8 m). Geometry is taken from the public benchmark map
  blender/random_columns.obj of Penicka & Scaramuzza's sampling-based minimum-time planner
  (uzh-rpg/sb_min_time_quadrotor_planning). Case 0 is the public 'columns 0' case of that repository's sst.yaml,
  (0, -6, 1.3) -> (0, 7.5, 1.3), 13.5 m. The paper's cases 1-3 are not public: pafl chose cases 1-2 as further
  13.5 m straight-line-class cases and case 3 as a 20 m diagonal-class case (paper flight times 1.10, 1.10 and
  1.40 s), all at z 1.3 m with at least 0.5 m clearance at start and goal and the start yaw pointing at the
  goal.
bounds: {min: [-10.0, -10.0, 0.0], max: [10.0, 10.0, 2.8]}   # flight volume; leaving it ends an episode
waypoint_radius: 0.3      # m, a waypoint/goal counts as reached within this distance
episode_time_s: 4.0       # time limit of one episode
obstacles:
  cylinders:  # vertical finite cylinders: [cx, cy, radius, z_min, z_max]
    - [0.0001, 0.0, 0.1, 0.0, 2.8]
    - [4.2399, 0.4669, 0.1, 0.0, 2.8]
    - [-5.6263, -6.8467, 0.1, 0.0, 2.8]
    - [6.6115, 6.5369, 0.1, 0.0, 2.8]
    - [9.4104, 9.6874, 0.1, 0.0, 2.8]
    - [9.3054, -6.4793, 0.1, 0.0, 2.8]
    - [-1.8487, -3.1266, 0.1, 0.0, 2.8]
    - [5.7197, -5.0815, 0.1, 0.0, 2.8]
    - [-8.8263, -1.383, 0.1, 0.0, 2.8]
    - [-2.1947, -1.8464, 0.1, 0.0, 2.8]
    - [-3.9922, -9.317, 0.1, 0.0, 2.8]
    - [-9.0347, -5.3849, 0.1, 0.0, 2.8]
    - [0.8459, 0.1453, 0.1, 0.0, 2.8]
    - [3.1125, 2.9402, 0.1, 0.0, 2.8]
    - [-3.4509, -1.202, 0.1, 0.0, 2.8]
    - [3.6975, 9.3097, 0.1, 0.0, 2.8]
    - [-3.0722, 3.2957, 0.1, 0.0, 2.8]
    - [3.4553, -4.4171, 0.1, 0.0, 2.8]
    - [-7.998, 0.1268, 0.1, 0.0, 2.8]
    - [9.4075, -0.0665, 0.1, 0.0, 2.8]
    - [-6.7131, -5.4428, 0.1, 0.0, 2.8]
    - [-1.5964, 5.0927, 0.1, 0.0, 2.8]
    - [-9.448, -9.7059, 0.1, 0.0, 2.8]
    - [6.4932, 7.4048, 0.1, 0.0, 2.8]
    - [-8.4222, 1.5035, 0.1, 0.0, 2.8]
    - [-2.8344, -0.7072, 0.1, 0.0, 2.8]
    - [2.1649, -9.2956, 0.1, 0.0, 2.8]
    - [2.6637, -3.4877, 0.1, 0.0, 2.8]
    - [3.9851, -8.1607, 0.1, 0.0, 2.8]
    - [-2.8038, 1.0169, 0.1, 0.0, 2.8]
    - [6.0264, 2.4292, 0.1, 0.0, 2.8]
    - [-8.7825, -1.7695, 0.1, 0.0, 2.8]
    - [1.2094, -8.3167, 0.1, 0.0, 2.8]
    - [1.5999, 0.3092, 0.1, 0.0, 2.8]
    - [6.9521, -3.196, 0.1, 0.0, 2.8]
    - [-7.5865, 3.3902, 0.1, 0.0, 2.8]
    - [-0.7748, 8.4635, 0.1, 0.0, 2.8]
    - [-5.9613, -9.178, 0.1, 0.0, 2.8]
    - [4.3255, -2.1124, 0.1, 0.0, 2.8]
    - [0.7541, -4.4045, 0.1, 0.0, 2.8]
    - [-7.093, -3.4579, 0.1, 0.0, 2.8]
    - [-0.9786, 3.5504, 0.1, 0.0, 2.8]
    - [7.6607, 0.0693, 0.1, 0.0, 2.8]
    - [-5.2445, 5.2899, 0.1, 0.0, 2.8]
    - [-5.1486, 8.5941, 0.1, 0.0, 2.8]
    - [-6.9095, -9.5803, 0.1, 0.0, 2.8]
    - [1.9154, 0.3412, 0.1, 0.0, 2.8]
    - [-9.0417, 8.3759, 0.1, 0.0, 2.8]
    - [2.5301, 9.9342, 0.1, 0.0, 2.8]
    - [1.3617, -1.1698, 0.1, 0.0, 2.8]
    - [3.99, -1.3208, 0.1, 0.0, 2.8]
    - [1.3108, -8.1745, 0.1, 0.0, 2.8]
    - [-6.9312, 0.9457, 0.1, 0.0, 2.8]
    - [4.614, 7.909, 0.1, 0.0, 2.8]
    - [-5.3845, 0.0766, 0.1, 0.0, 2.8]
    - [3.084, -2.1982, 0.1, 0.0, 2.8]
    - [4.3716, 4.2475, 0.1, 0.0, 2.8]
    - [5.6485, -5.5705, 0.1, 0.0, 2.8]
    - [-7.232, 1.7687, 0.1, 0.0, 2.8]
    - [2.9852, -7.4171, 0.1, 0.0, 2.8]
    - [-0.7715, -7.5947, 0.1, 0.0, 2.8]
    - [-0.5173, 8.7254, 0.1, 0.0, 2.8]
    - [3.5522, -7.8959, 0.1, 0.0, 2.8]
    - [-6.2672, -9.3093, 0.1, 0.0, 2.8]
    - [5.3155, -2.4047, 0.1, 0.0, 2.8]
    - [-1.2441, 3.2491, 0.1, 0.0, 2.8]
    - [-0.0224, 6.3776, 0.1, 0.0, 2.8]
    - [-3.0437, -1.384, 0.1, 0.0, 2.8]
    - [-5.8424, 9.4776, 0.1, 0.0, 2.8]
    - [-9.1112, 3.9786, 0.1, 0.0, 2.8]
    - [4.0521, 3.925, 0.1, 0.0, 2.8]
    - [2.2937, 3.7233, 0.1, 0.0, 2.8]
    - [2.2267, 0.7483, 0.1, 0.0, 2.8]
    - [-4.844, 3.382, 0.1, 0.0, 2.8]
    - [1.0587, -6.6519, 0.1, 0.0, 2.8]
    - [9.3753, -2.4983, 0.1, 0.0, 2.8]
    - [2.2425, -8.6013, 0.1, 0.0, 2.8]
    - [6.8208, 3.2833, 0.1, 0.0, 2.8]
    - [7.7006, -9.5986, 0.1, 0.0, 2.8]
    - [7.7965, -6.377, 0.1, 0.0, 2.8]
    - [-0.06, -3.1112, 0.1, 0.0, 2.8]
    - [8.0425, -4.809, 0.1, 0.0, 2.8]
    - [-6.3686, -8.6593, 0.1, 0.0, 2.8]
    - [9.8235, 5.2467, 0.1, 0.0, 2.8]
    - [-2.7603, 6.5666, 0.1, 0.0, 2.8]
    - [7.8137, -1.2409, 0.1, 0.0, 2.8]
    - [-4.5951, -2.6797, 0.1, 0.0, 2.8]
    - [-4.7747, -7.6103, 0.1, 0.0, 2.8]
    - [7.9849, 8.2826, 0.1, 0.0, 2.8]
    - [-0.9176, 2.6004, 0.1, 0.0, 2.8]
    - [4.1253, 5.4087, 0.1, 0.0, 2.8]
    - [3.3163, -4.0394, 0.1, 0.0, 2.8]
    - [-2.2695, 7.3823, 0.1, 0.0, 2.8]
    - [4.3672, -6.3379, 0.1, 0.0, 2.8]
    - [7.1471, 9.8186, 0.1, 0.0, 2.8]
    - [7.4777, 3.2784, 0.1, 0.0, 2.8]
    - [2.3122, -2.5043, 0.1, 0.0, 2.8]
    - [3.0542, 0.3189, 0.1, 0.0, 2.8]
    - [1.5098, 7.9099, 0.1, 0.0, 2.8]
    - [-3.1045, -5.6854, 0.1, 0.0, 2.8]
    - [2.1399, -8.2152, 0.1, 0.0, 2.8]
  boxes:  # boxes, possibly yawed about z: center, full size, yaw_deg
    - {name: floor, center: [0.0, 0.0, 0.05], size: [20.0, 20.0, 0.1], yaw_deg: 0.0}
    - {name: roof, center: [0.0, 0.0, 2.75], size: [20.0, 20.0, 0.1], yaw_deg: 0.0}
  slabs: []  # horizontal plates with rectangular holes (axis-aligned)
  rect_gates: []  # two square posts + top bar, open bottom; center = mid-height between the posts (the clear opening is post/2 lower, under the top bar); yaw_deg = traversal direction
  circle_gates: []  # flat annulus, normal along the traversal direction yaw_deg
cases:
  - {name: case0, start: [0.0, -6.0, 1.3], goal: [0.0, 7.5, 1.3], waypoints: [], start_yaw_deg: 90.0, source: public}
  - {name: case1, start: [-6.75, 0.0, 1.3], goal: [6.75, 0.0, 1.3], waypoints: [], start_yaw_deg: 0.0, source: chosen by pafl (13.5 m straight-line class like case0 but along +x through the central column)}
  - {name: case2, start: [6.75, 4.0, 1.3], goal: [-6.75, 4.0, 1.3], waypoints: [], start_yaw_deg: 180.0, source: chosen by pafl (13.5 m straight-line class along -x at y 4 whose straight line grazes columns)}
  - {name: case3, start: [7.07, -7.07, 1.3], goal: [-7.07, 7.07, 1.3], waypoints: [], start_yaw_deg: 135.0, source: chosen by pafl (20 m diagonal class across the whole column field)}
