# roadmap_builder: map + roadmap for the planner. Every key is optional but map_file (or map_topic); the value shown is the default.

# map_server-format YAML (image, resolution, origin [x, y, 0], negate, occupied_thresh, free_thresh, mode).
# Occupied, unknown and out-of-map cells all block the drone.
# map_file: $(find uav_mdp_nav)/maps/paper_room.yaml   (set by the launch file)
# Without map_file: the nav_msgs/OccupancyGrid topic the map comes from (a map_server, a SLAM node; e.g. map), waited
# for ("waiting for the map on /map" at once and every 5 s); the map is then not republished on `map`. "" = none:
# map_file is required. Either way the node serves static_map (nav_msgs/GetMap) and publishes map_metadata, as
# map_server does.
map_topic: ""

# A roadmap YAML (frame_id, nodes [{id, x, y}], edges [{from, to, length_m}]) to load instead of building one.
# Every state and edge is checked against the map with the footprint; a collision stops the node.
roadmap_file: ""
# Write the roadmap in use (loaded or built) to this file ("" = don't).
save_roadmap_file: ""
frame_id: map
# Radius of the drone's disc footprint (m, > 0): a Bebop2 with its hull.
footprint_radius_m: 0.25

# PRM build, when roadmap_file is empty (OMPL; every edge checked with the swept footprint every 2.5 cm, then FCL).
prm_planner: prm            # prm | prmstar
prm_nodes: 300              # states to grow the roadmap to (>= 0; 0 = time budget only)
prm_k_nearest: 10           # PRM: connect each state to up to this many nearest (>= 1)
prm_connection_radius_m: 0.0  # PRM: > 0 connects every pair within this radius instead of k nearest
prm_time_budget_s: 0.0      # > 0: stop after this long even if prm_nodes is not reached
prm_seed: 1                 # same seed, map and parameters => the same roadmap
# Connecting growth: after prm_nodes uniform states, keep adding states (half of them from OMPL's narrow-passage
# samplers: Bridge test, Gaussian, obstacle-based, maximum clearance) until every connected region of the free
# space (the distance field's cells where the footprint fits) holds one roadmap component. A map already connected
# at prm_nodes gets no extra state.
prm_connect_regions: true        # false: stop at prm_nodes
prm_connect_extra_nodes: 4000    # at most this many states beyond prm_nodes (>= 0)
prm_connect_time_budget_s: 10.0  # > 0: stop connecting after this long (s); 0 = the state budget only
prm_narrow_fraction: 0.5         # share of connecting samples from the narrow-passage samplers, in [0, 1]
prm_narrow_stddev_m: 0.3         # Bridge-test / Gaussian samplers: spread of the second point (m, > 0)
prm_min_region_area_m2: 0.01     # free-space regions smaller than this (m^2, >= 0) need no roadmap state
