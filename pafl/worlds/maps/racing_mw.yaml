# pafl world map "racing_mw": one self-contained world; provenance of geometry and cases is in description.
name: racing_mw
description: >-
  Racing MW world: the same two-storey racing arena (x [-7, 13], y [-9.55, 10.45], z [0, 5.6] m) of the public
  benchmark map blender/arena_track_obstacles_multistory.obj of Penicka & Scaramuzza's sampling-based
  minimum-time planner (uzh-rpg/sb_min_time_quadrotor_planning): ground plate, a mid floor at z 2.775-2.825 m
  with four rectangular holes for changing storey, a ceiling plate at z 5.575-5.625 m, 65 columns of radius 0.10
  m (18 on the ground storey, 47 on the upper storey), 5 rectangular open-bottom gates (2 x 2 m, 0.03 m posts)
  on the ground storey and 2 circular gates (annulus 0.75-1.0 m, 0.03 m thick) on the upper storey; gate yaw_deg
  is the traversal direction of sst.yaml. The single case is the 7-gate two-storey track from a commented-out
  'arena spec' block of that repository's sst.yaml, the best available public candidate for the paper's Racing
  MW track: start (-5, 4.5, 1.2), the seven gate waypoints in order (gate1_circ, gate2, gate3, gate4_circ,
  gate5, gate6, gate0), goal (-6, 0, 1.0); straight-line length through all waypoints 72.0 m. The source's
  position tolerance diameter 0.6 m gives waypoint_radius 0.3 m, which applies to the goal and scales the
  waypoint reward; each waypoint names its gate (case gates:) and is passed by flying through that gate's
  opening in its traversal direction (pafl/worlds/gates.py); start yaw is the first entry of its
  gates_orientations (0 deg), the gate yaws equal the gates' yaw_deg.
bounds: {min: [-7.0, -9.55, 0.0], max: [13.0, 10.45, 5.6]}   # flight volume; leaving it ends an episode
waypoint_radius: 0.3      # m, the goal counts as reached within this distance (waypoints: through their gates); scales r_wp
episode_time_s: 20.0       # time limit of one episode
obstacles:
  cylinders:  # vertical finite cylinders: [cx, cy, radius, z_min, z_max]
    - [12.0638, 0.1757, 0.1, 0.0, 2.8]
    - [11.0838, -3.1165, 0.1, 0.0, 2.8]
    - [6.75, 7.9836, 0.1, 0.0, 2.8]
    - [9.1238, 2.2588, 0.1, 0.0, 2.8]
    - [8.1438, -6.9258, 0.1, 0.0, 2.8]
    - [7.1638, -5.1125, 0.1, 0.0, 2.8]
    - [6.1838, -1.265, 0.1, 0.0, 2.8]
    - [5.2038, 3.3696, 0.1, 0.0, 2.8]
    - [4.2238, -1.8229, 0.1, 0.0, 2.8]
    - [3.2438, -3.4038, 0.1, 0.0, 2.8]
    - [2.2638, 2.855, 0.1, 0.0, 2.8]
    - [1.2838, -4.599, 0.1, 0.0, 2.8]
    - [0.3038, 6.9876, 0.1, 0.0, 2.8]
    - [-0.6762, -7.5612, 0.1, 0.0, 2.8]
    - [-1.6562, 5.6846, 0.1, 0.0, 2.8]
    - [-3.675, -5.8739, 0.1, 0.0, 2.8]
    - [-3.6162, 0.2663, 0.1, 0.0, 2.8]
    - [-4.5962, -1.5979, 0.1, 0.0, 2.8]
    - [-6.53, -0.9343, 0.1, 2.8, 5.6]
    - [-6.13, -4.2264, 0.1, 2.8, 5.6]
    - [-5.73, 9.8942, 0.1, 2.8, 5.6]
    - [-5.33, 1.1489, 0.1, 2.8, 5.6]
    - [-4.93, -8.0358, 0.1, 2.8, 5.6]
    - [-3.2809, -5.7973, 0.1, 2.8, 5.6]
    - [-4.13, -2.3749, 0.1, 2.8, 5.6]
    - [-3.73, 8.6248, 0.1, 2.8, 5.6]
    - [-3.33, -2.9328, 0.1, 2.8, 5.6]
    - [-2.93, -4.5138, 0.1, 2.8, 5.6]
    - [-2.53, 9.6194, 0.1, 2.8, 5.6]
    - [-1.0844, -5.5751, 0.1, 2.8, 5.6]
    - [-1.73, 5.8776, 0.1, 2.8, 5.6]
    - [-1.33, -8.6712, 0.1, 2.8, 5.6]
    - [-0.93, 4.5746, 0.1, 2.8, 5.6]
    - [-0.53, -6.6717, 0.1, 2.8, 5.6]
    - [0.7038, 0.2736, 0.1, 2.8, 5.6]
    - [0.27, -2.7079, 0.1, 2.8, 5.6]
    - [0.67, 2.8087, 0.1, 2.8, 5.6]
    - [2.7643, 0.0959, 0.1, 2.8, 5.6]
    - [1.47, 3.1138, 0.1, 2.8, 5.6]
    - [1.87, -8.6443, 0.1, 2.8, 5.6]
    - [2.27, 7.1945, 0.1, 2.8, 5.6]
    - [2.67, 7.096, 0.1, 2.8, 5.6]
    - [3.07, -4.3777, 0.1, 2.8, 5.6]
    - [3.47, -2.071, 0.1, 2.8, 5.6]
    - [3.87, -9.296, 0.1, 2.8, 5.6]
    - [4.27, -4.6855, 0.1, 2.8, 5.6]
    - [4.67, -8.7403, 0.1, 2.8, 5.6]
    - [5.07, 5.2845, 0.1, 2.8, 5.6]
    - [5.47, -2.2187, 0.1, 2.8, 5.6]
    - [5.87, 4.0346, 0.1, 2.8, 5.6]
    - [6.27, -4.7128, 0.1, 2.8, 5.6]
    - [6.67, 2.7426, 0.1, 2.8, 5.6]
    - [7.07, 0.0002, 0.1, 2.8, 5.6]
    - [7.47, -0.8441, 0.1, 2.8, 5.6]
    - [7.87, 5.0529, 0.1, 2.8, 5.6]
    - [8.27, -2.3746, 0.1, 2.8, 5.6]
    - [8.67, -8.4487, 0.1, 2.8, 5.6]
    - [9.07, 8.503, 0.1, 2.8, 5.6]
    - [9.47, 5.8198, 0.1, 2.8, 5.6]
    - [9.87, -3.9265, 0.1, 2.8, 5.6]
    - [10.27, 8.4889, 0.1, 2.8, 5.6]
    - [10.67, 1.9213, 0.1, 2.8, 5.6]
    - [11.07, -4.7695, 0.1, 2.8, 5.6]
    - [11.47, 6.1984, 0.1, 2.8, 5.6]
    - [11.87, 3.4172, 0.1, 2.8, 5.6]
  boxes: []  # boxes, possibly yawed about z: center, full size, yaw_deg
  slabs:  # horizontal plates with rectangular holes (axis-aligned)
    - {name: Ground, x: [-7.0, 13.0], y: [-9.55, 10.45], z: [-0.025, 0.025], holes: []}
    - {name: Ground2, x: [-7.0, 13.0], y: [-9.55, 10.45], z: [2.775, 2.825], holes: [{x: [-5.544, -3.867], y: [-7.424, -5.424]}, {x: [-3.586, -1.909], y: [-1.074, 0.926]}, {x: [-0.144, 3.283], y: [-7.424, -5.424]}, {x: [2.109, 3.786], y: [0.252, 2.252]}]}
    - {name: Ground3, x: [-7.0, 13.0], y: [-9.55, 10.45], z: [5.575, 5.625], holes: []}
  rect_gates:  # two square posts + top bar, open bottom; center = mid-height between the posts (the clear opening is post/2 lower, under the top bar); yaw_deg = traversal direction
    - {name: gate2, center: [8.669, 6.693, 1.0], yaw_deg: -20.0, width: 2.0, height: 2.0, post: 0.03}
    - {name: gate3, center: [9.202, -3.608, 1.0], yaw_deg: -126.0, width: 2.0, height: 2.0, post: 0.03}
    - {name: gate5, center: [-2.393, -6.228, 1.0], yaw_deg: 0.0, width: 2.0, height: 2.0, post: 0.03}
    - {name: gate6, center: [4.232, -0.66, 1.0], yaw_deg: 72.0, width: 2.0, height: 2.0, post: 0.03}
    - {name: gate0, center: [-2.659, 6.663, 1.0], yaw_deg: -160.0, width: 2.0, height: 2.0, post: 0.03}
  circle_gates:  # flat annulus, normal along the traversal direction yaw_deg
    - {name: gate1_circ, center: [-0.656, -1.362, 3.9], yaw_deg: 0.0, inner_radius: 0.75, outer_radius: 1.0, thickness: 0.03}
    - {name: gate4_circ, center: [-2.388, -5.996, 3.9], yaw_deg: -180.0, inner_radius: 0.75, outer_radius: 1.0, thickness: 0.03}
cases:
  - {name: case0, start: [-5.0, 4.5, 1.2], goal: [-6.0, 0.0, 1.0], waypoints: [[-0.66, -1.36, 3.9], [8.67, 6.69, 1.0], [9.2, -3.6, 1.0], [-2.39, -6.0, 3.9], [-2.39, -6.23, 1.0], [4.23, -0.66, 1.0], [-2.66, 6.66, 1.0]], gates: [gate1_circ, gate2, gate3, gate4_circ, gate5, gate6, gate0], start_yaw_deg: 0.0, source: public (commented-out arena spec block of sst.yaml)}
