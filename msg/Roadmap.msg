# The roadmap (PRM or hand-written): the MDP's states and the hops between them. Latched on /roadmap.
Header header            # frame_id: the frame of the node positions
RoadmapNode[] nodes
RoadmapEdge[] edges
float64 footprint_radius_m   # the disc every edge was checked with
