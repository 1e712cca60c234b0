# A five-state roadmap in maps/paper_room.yaml's south-west corner: the fuzz targets' small seed (a roadmap, and
# through `plan` a transitions file with its phase tables).
frame_id: map
nodes:
  - {id: 0, x: 0.0, y: 0.0}
  - {id: 1, x: -0.5, y: -0.5}
  - {id: 2, x: 1.2, y: -0.4}
  - {id: 5, x: -0.5, y: 1.0}
  - {id: 6, x: 1.2, y: 1.0}
edges:
  - {from: 0, to: 1, length_m: 0.7071}
  - {from: 0, to: 2, length_m: 1.2649}
  - {from: 0, to: 5, length_m: 1.118}
  - {from: 0, to: 6, length_m: 1.562}
  - {from: 1, to: 2, length_m: 1.7029}
  - {from: 1, to: 5, length_m: 1.5}
  - {from: 2, to: 6, length_m: 1.4}
  - {from: 5, to: 6, length_m: 1.7}
