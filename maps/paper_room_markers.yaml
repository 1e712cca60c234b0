# ArUco markers of the paper room (6 m x 8 m, origin at the lower-left corner, x in [0, 6], y in [0, 8]).
# Beside maps/paper_room.yaml (the occupancy map, same extent). Read by MarkerMap::loadYaml.
#   dictionary: OpenCV predefined ArUco dictionary name
#   id: marker id (< dictionary size), unique
#   x, y: centre of the marker on the wall, m (map frame)
#   yaw: direction the marker's face points (outward normal, into the room), rad
#   size_m: side length of the black square, m (the printed white quiet zone is extra)
#   z: centre height, m (optional; default: the camera height, so the drone sees the markers head-on)
# 22 markers, 1.2 m apart along each wall, 0.2 m side.
dictionary: DICT_4X4_50
markers:
  - {id: 0, x: 0.60, y: 0.00, yaw: 1.5707963, size_m: 0.20}  # south wall, facing +y
  - {id: 1, x: 1.80, y: 0.00, yaw: 1.5707963, size_m: 0.20}
  - {id: 2, x: 3.00, y: 0.00, yaw: 1.5707963, size_m: 0.20}
  - {id: 3, x: 4.20, y: 0.00, yaw: 1.5707963, size_m: 0.20}
  - {id: 4, x: 5.40, y: 0.00, yaw: 1.5707963, size_m: 0.20}
  - {id: 5, x: 6.00, y: 0.80, yaw: 3.1415927, size_m: 0.20}  # east wall, facing -x
  - {id: 6, x: 6.00, y: 2.00, yaw: 3.1415927, size_m: 0.20}
  - {id: 7, x: 6.00, y: 3.20, yaw: 3.1415927, size_m: 0.20}
  - {id: 8, x: 6.00, y: 4.40, yaw: 3.1415927, size_m: 0.20}
  - {id: 9, x: 6.00, y: 5.60, yaw: 3.1415927, size_m: 0.20}
  - {id: 10, x: 6.00, y: 6.80, yaw: 3.1415927, size_m: 0.20}
  - {id: 11, x: 5.40, y: 8.00, yaw: -1.5707963, size_m: 0.20}  # north wall, facing -y
  - {id: 12, x: 4.20, y: 8.00, yaw: -1.5707963, size_m: 0.20}
  - {id: 13, x: 3.00, y: 8.00, yaw: -1.5707963, size_m: 0.20}
  - {id: 14, x: 1.80, y: 8.00, yaw: -1.5707963, size_m: 0.20}
  - {id: 15, x: 0.60, y: 8.00, yaw: -1.5707963, size_m: 0.20}
  - {id: 16, x: 0.00, y: 6.80, yaw: 0.0, size_m: 0.20}  # west wall, facing +x
  - {id: 17, x: 0.00, y: 5.60, yaw: 0.0, size_m: 0.20}
  - {id: 18, x: 0.00, y: 4.40, yaw: 0.0, size_m: 0.20}
  - {id: 19, x: 0.00, y: 3.20, yaw: 0.0, size_m: 0.20}
  - {id: 20, x: 0.00, y: 2.00, yaw: 0.0, size_m: 0.20}
  - {id: 21, x: 0.00, y: 0.80, yaw: 0.0, size_m: 0.20}
