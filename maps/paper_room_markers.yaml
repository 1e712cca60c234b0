# ArUco markers of the paper room (6 m x 8 m, map x in [-1, 5], y in [-1, 7]; inner wall faces at x = -0.9, 4.9
# and y = -0.9, 6.9), on the inner faces of the four outer walls.
# Beside maps/paper_room.yaml (the occupancy map, same extent). Read by MarkerMap::loadYaml.
#   dictionary: OpenCV predefined ArUco dictionary name
#   id: marker id (< dictionary size), unique
#   x, y: centre of the marker on the wall, m (map frame)
#   yaw: direction the marker's face points (outward normal, into the room), rad
#   size_m: side length of the black square, m (the printed white quiet zone is extra)
#   z: centre height, m (optional; default: the camera height, so the drone sees the markers head-on)
# 22 markers, about 1.2 m apart along each wall, 0.2 m side.
dictionary: DICT_4X4_50
markers:
  - {id: 0, x: -0.32, y: -0.90, yaw: 1.5707963, size_m: 0.20}  # south wall, facing +y
  - {id: 1, x: 0.84, y: -0.90, yaw: 1.5707963, size_m: 0.20}
  - {id: 2, x: 2.00, y: -0.90, yaw: 1.5707963, size_m: 0.20}
  - {id: 3, x: 3.16, y: -0.90, yaw: 1.5707963, size_m: 0.20}
  - {id: 4, x: 4.32, y: -0.90, yaw: 1.5707963, size_m: 0.20}
  - {id: 5, x: 4.90, y: -0.12, yaw: 3.1415927, size_m: 0.20}  # east wall, facing -x
  - {id: 6, x: 4.90, y: 1.05, yaw: 3.1415927, size_m: 0.20}
  - {id: 7, x: 4.90, y: 2.22, yaw: 3.1415927, size_m: 0.20}
  - {id: 8, x: 4.90, y: 3.39, yaw: 3.1415927, size_m: 0.20}
  - {id: 9, x: 4.90, y: 4.56, yaw: 3.1415927, size_m: 0.20}
  - {id: 10, x: 4.90, y: 5.73, yaw: 3.1415927, size_m: 0.20}
  - {id: 11, x: 4.32, y: 6.90, yaw: -1.5707963, size_m: 0.20}  # north wall, facing -y
  - {id: 12, x: 3.16, y: 6.90, yaw: -1.5707963, size_m: 0.20}
  - {id: 13, x: 2.00, y: 6.90, yaw: -1.5707963, size_m: 0.20}
  - {id: 14, x: 0.84, y: 6.90, yaw: -1.5707963, size_m: 0.20}
  - {id: 15, x: -0.32, y: 6.90, yaw: -1.5707963, size_m: 0.20}
  - {id: 16, x: -0.90, y: 5.73, yaw: 0.0, size_m: 0.20}  # west wall, facing +x
  - {id: 17, x: -0.90, y: 4.56, yaw: 0.0, size_m: 0.20}
  - {id: 18, x: -0.90, y: 3.39, yaw: 0.0, size_m: 0.20}
  - {id: 19, x: -0.90, y: 2.22, yaw: 0.0, size_m: 0.20}
  - {id: 20, x: -0.90, y: 1.05, yaw: 0.0, size_m: 0.20}
  - {id: 21, x: -0.90, y: -0.12, yaw: 0.0, size_m: 0.20}
