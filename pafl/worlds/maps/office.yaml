# pafl world map "office": one self-contained world; provenance of geometry and cases is in description.
name: office
description: >-
  Office world, a pafl STAND-IN: the paper's Office map (repairing_office.obj of the
  uzh-rpg/sb_min_time_quadrotor_planning benchmark set of Penicka & Scaramuzza) is not public, so this is an
  invented indoor floor of 20 x 20 x 3 m with floor and ceiling plates, 0.2 m outer walls and three 0.15 m
  interior walls that split it into four rooms: wall_a (x = -3) with doors D1 (y -6.0 to -4.8) and D2 (y 4.0 to
  5.4), wall_b (y = 2, x > -3) with doors D3 (x 0.5 to 1.7) and D4 (x 6.0 to 7.0), wall_c (x = 4, y < 2) with
  door D5 (y -3.5 to -2.2). Doors are 1.0-1.4 m wide and 2.1 m high with a lintel box above. 13 furniture boxes
  (desks 0.75 m high, cabinets 1.2 m, shelves and racks 2.0 m, a crate), some yawed. All four cases are chosen
  by pafl at z 1.3 m: start and goal lie in different rooms so every path passes at least one door;
  straight-line lengths 15.3-20.2 m for the paper's Office flight times of 1.46-1.92 s; start and goal have at
  least 0.5 m clearance and the start yaw points at the goal.
bounds: {min: [-10.0, -10.0, 0.0], max: [10.0, 10.0, 3.0]}   # flight volume; leaving it ends an episode
waypoint_radius: 0.3      # m, a waypoint/goal counts as reached within this distance
episode_time_s: 5.0       # time limit of one episode
obstacles:
  cylinders: []  # vertical finite cylinders: [cx, cy, radius, z_min, z_max]
  boxes:  # boxes, possibly yawed about z: center, full size, yaw_deg
    - {name: floor, center: [0.0, 0.0, 0.05], size: [20.0, 20.0, 0.1], yaw_deg: 0.0}
    - {name: ceiling, center: [0.0, 0.0, 2.95], size: [20.0, 20.0, 0.1], yaw_deg: 0.0}
    - {name: wall_north, center: [0.0, 9.9, 1.5], size: [20.0, 0.2, 3.0], yaw_deg: 0.0}
    - {name: wall_south, center: [0.0, -9.9, 1.5], size: [20.0, 0.2, 3.0], yaw_deg: 0.0}
    - {name: wall_east, center: [9.9, 0.0, 1.5], size: [0.2, 20.0, 3.0], yaw_deg: 0.0}
    - {name: wall_west, center: [-9.9, 0.0, 1.5], size: [0.2, 20.0, 3.0], yaw_deg: 0.0}
    - {name: wall_a_0, center: [-3.0, -7.9, 1.5], size: [0.15, 3.8, 3.0], yaw_deg: 0.0}
    - {name: lintel_wall_a_1, center: [-3.0, -5.4, 2.55], size: [0.15, 1.2, 0.9], yaw_deg: 0.0}
    - {name: wall_a_1, center: [-3.0, -0.4, 1.5], size: [0.15, 8.8, 3.0], yaw_deg: 0.0}
    - {name: lintel_wall_a_2, center: [-3.0, 4.7, 2.55], size: [0.15, 1.4, 0.9], yaw_deg: 0.0}
    - {name: wall_a_2, center: [-3.0, 7.6, 1.5], size: [0.15, 4.4, 3.0], yaw_deg: 0.0}
    - {name: wall_b_0, center: [-1.2125, 2.0, 1.5], size: [3.425, 0.15, 3.0], yaw_deg: 0.0}
    - {name: lintel_wall_b_1, center: [1.1, 2.0, 2.55], size: [1.2, 0.15, 0.9], yaw_deg: 0.0}
    - {name: wall_b_1, center: [3.85, 2.0, 1.5], size: [4.3, 0.15, 3.0], yaw_deg: 0.0}
    - {name: lintel_wall_b_2, center: [6.5, 2.0, 2.55], size: [1.0, 0.15, 0.9], yaw_deg: 0.0}
    - {name: wall_b_2, center: [8.4, 2.0, 1.5], size: [2.8, 0.15, 3.0], yaw_deg: 0.0}
    - {name: wall_c_0, center: [4.0, -6.65, 1.5], size: [0.15, 6.3, 3.0], yaw_deg: 0.0}
    - {name: lintel_wall_c_1, center: [4.0, -2.85, 2.55], size: [0.15, 1.3, 0.9], yaw_deg: 0.0}
    - {name: wall_c_1, center: [4.0, -0.1375, 1.5], size: [0.15, 4.125, 3.0], yaw_deg: 0.0}
    - {name: desk_w1, center: [-7.5, -2.0, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 0.0}
    - {name: desk_w2, center: [-5.0, -2.0, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 0.0}
    - {name: desk_w3, center: [-7.0, 2.5, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 30.0}
    - {name: shelf_w1, center: [-9.55, 4.0, 1.0], size: [0.4, 2.0, 2.0], yaw_deg: 0.0}
    - {name: cabinet_w1, center: [-4.0, 7.5, 0.6], size: [0.6, 0.5, 1.2], yaw_deg: 15.0}
    - {name: meeting_table, center: [3.0, 6.0, 0.375], size: [3.0, 1.2, 0.75], yaw_deg: -20.0}
    - {name: shelf_ne, center: [9.55, 6.0, 1.0], size: [0.4, 2.5, 2.0], yaw_deg: 0.0}
    - {name: cabinet_ne, center: [-1.5, 9.45, 0.6], size: [1.0, 0.5, 1.2], yaw_deg: 0.0}
    - {name: desk_s1, center: [0.5, -5.0, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 90.0}
    - {name: bookshelf_s, center: [0.5, -1.0, 1.0], size: [2.0, 0.4, 2.0], yaw_deg: 25.0}
    - {name: rack_se1, center: [6.5, -5.0, 1.0], size: [3.0, 0.5, 2.0], yaw_deg: 0.0}
    - {name: rack_se2, center: [6.5, -8.0, 1.0], size: [3.0, 0.5, 2.0], yaw_deg: 0.0}
    - {name: crate_se, center: [8.5, -1.0, 0.5], size: [1.0, 1.0, 1.0], yaw_deg: 40.0}
  slabs: []  # horizontal plates with rectangular holes (axis-aligned)
  rect_gates: []  # two square posts + top bar, open bottom; center = mid-height between the posts (the clear opening is post/2 lower, under the top bar); yaw_deg = traversal direction
  circle_gates: []  # flat annulus, normal along the traversal direction yaw_deg
rooms:  # the rooms the interior walls make (the storage room split at rack_se1); free space passes between them
        # only through the doorways below
  - {name: west, min: [-10.0, -10.0, 0.0], max: [-3.0, 10.0, 3.0]}
  - {name: south, min: [-3.0, -10.0, 0.0], max: [4.0, 2.0, 3.0]}
  - {name: storage, min: [4.0, -5.0, 0.0], max: [10.0, 2.0, 3.0]}         # north of rack_se1
  - {name: storage_aisle, min: [4.0, -10.0, 0.0], max: [10.0, -5.0, 3.0]}  # south of it (the racks' aisle)
  - {name: meeting, min: [-3.0, 2.0, 0.0], max: [10.0, 10.0, 3.0]}
doorways:  # each door's free opening through its wall: jamb to jamb, floor top (0.1 m) to lintel (2.1 m)
  - {name: D1, rooms: [west, south], min: [-3.075, -6.0, 0.1], max: [-2.925, -4.8, 2.1]}
  - {name: D2, rooms: [west, meeting], min: [-3.075, 4.0, 0.1], max: [-2.925, 5.4, 2.1]}
  - {name: D3, rooms: [south, meeting], min: [0.5, 1.925, 0.1], max: [1.7, 2.075, 2.1]}
  - {name: D4, rooms: [meeting, storage], min: [6.0, 1.925, 0.1], max: [7.0, 2.075, 2.1]}
  - {name: D5, rooms: [south, storage], min: [3.925, -3.5, 0.1], max: [4.075, -2.2, 2.1]}
  # across rack_se1's mid-plane (y -5; the rack: x 5-8, 2.0 m high): west of it, over it, east of it. Each reaches 0.15 m
  # (the contact distance) past the rack's edge, so that once shrunk by it the three still cover every free point
  # round the rack's convex edges
  - {name: R1w, rooms: [storage, storage_aisle], min: [4.075, -5.075, 0.1], max: [5.15, -4.925, 2.9]}
  - {name: R1o, rooms: [storage, storage_aisle], min: [4.85, -5.075, 1.85], max: [8.15, -4.925, 2.9]}
  - {name: R1e, rooms: [storage, storage_aisle], min: [7.85, -5.075, 0.1], max: [9.8, -4.925, 2.9]}
cases:
  - {name: case0, start: [-7.5, -7.0, 1.3], goal: [6.5, 7.5, 1.3], waypoints: [], start_yaw_deg: 46.0, source: chosen by pafl (20.2 m from the west open-plan room to the north-east meeting room)}
  - {name: case1, start: [-7.5, 7.0, 1.3], goal: [7.0, -6.5, 1.3], waypoints: [], start_yaw_deg: -43.0, source: chosen by pafl (19.8 m from the west room to the south-east storage room)}
  - {name: case2, start: [-1.0, -8.0, 1.3], goal: [5.0, 8.0, 1.3], waypoints: [], start_yaw_deg: 69.4, source: chosen by pafl (17.1 m from the south room to the north-east meeting room)}
  - {name: case3, start: [-8.0, 0.0, 1.3], goal: [7.0, -3.0, 1.3], waypoints: [], start_yaw_deg: -11.3, source: chosen by pafl (15.3 m from the west room to the south-east storage room)}
