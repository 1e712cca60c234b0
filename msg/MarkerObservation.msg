# One ArUco marker seen by the drone's front camera: the range/bearing measurement z of the paper's eq. 5 (with the
# corrected bearing sign, docs/errata.md E5) and its covariance R of eq. 6.
uint32 id              # marker id in the marker map's dictionary
float64 range_m        # horizontal distance camera -> marker centre, m
float64 bearing_rad    # marker centre from the optical axis (the drone's heading), counter-clockwise positive, rad
float64 incidence_rad  # angle between the marker's outward normal and the line of sight, rad (eq. 6's phi)
float64[4] covariance  # R, row-major 2x2 over (range_m, bearing_rad): m^2, m rad, m rad, rad^2
