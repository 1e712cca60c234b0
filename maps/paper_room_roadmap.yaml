# Hand-written roadmap for maps/paper_room.yaml (after the paper's Fig. 2 / Table I numbering).
# Three ways cross the central wall (y in [2.5, 3.5]): 8-12-14 through the 0.8 m west gap (state 12 sits in it,
# 0.15 m to spare each side of the 0.25 m disc), 9-27-16 through the 1.1 m middle gap (0.30 m to spare) and the
# detour 11-13-17 through the 1.9 m east passage. 0 = (0, 0) and 15 = (1, 4) are the start and goal of the
# paper's controller experiment. Lengths are Euclidean, metres.
frame_id: map
nodes:
  - {id: 0, x: 0.0, y: 0.0}
  - {id: 1, x: -0.5, y: -0.5}
  - {id: 2, x: 1.2, y: -0.4}
  - {id: 3, x: 2.6, y: -0.4}
  - {id: 4, x: 4.2, y: -0.4}
  - {id: 5, x: -0.5, y: 1.0}
  - {id: 6, x: 1.2, y: 1.0}
  - {id: 7, x: 4.2, y: 1.0}
  - {id: 8, x: -0.5, y: 2.0}
  - {id: 9, x: 1.75, y: 2.0}
  - {id: 10, x: 2.6, y: 1.8}
  - {id: 11, x: 4.0, y: 2.2}
  - {id: 12, x: -0.5, y: 3.0}
  - {id: 13, x: 3.95, y: 3.0}
  - {id: 14, x: -0.5, y: 4.0}
  - {id: 15, x: 1.0, y: 4.0}
  - {id: 16, x: 1.75, y: 4.1}
  - {id: 17, x: 4.0, y: 3.9}
  - {id: 18, x: -0.5, y: 5.2}
  - {id: 19, x: 0.6, y: 5.4}
  - {id: 20, x: 2.8, y: 5.4}
  - {id: 21, x: 3.9, y: 5.6}
  - {id: 22, x: -0.5, y: 6.4}
  - {id: 23, x: 0.8, y: 6.4}
  - {id: 24, x: 1.7, y: 6.4}
  - {id: 25, x: 2.9, y: 6.4}
  - {id: 26, x: 4.3, y: 6.4}
  - {id: 27, x: 1.75, y: 3.0}
edges:
  - {from: 0, to: 1, length_m: 0.7071}
  - {from: 0, to: 2, length_m: 1.2649}
  - {from: 0, to: 5, length_m: 1.118}
  - {from: 0, to: 6, length_m: 1.562}
  - {from: 1, to: 2, length_m: 1.7029}
  - {from: 1, to: 5, length_m: 1.5}
  - {from: 2, to: 3, length_m: 1.4}
  - {from: 2, to: 6, length_m: 1.4}
  - {from: 3, to: 4, length_m: 1.6}
  - {from: 4, to: 7, length_m: 1.4}
  - {from: 5, to: 6, length_m: 1.7}
  - {from: 5, to: 8, length_m: 1.0}
  - {from: 6, to: 9, length_m: 1.1413}
  - {from: 6, to: 10, length_m: 1.6125}
  - {from: 7, to: 10, length_m: 1.7889}
  - {from: 7, to: 11, length_m: 1.2166}
  - {from: 8, to: 9, length_m: 2.25}
  - {from: 8, to: 12, length_m: 1.0}
  - {from: 9, to: 10, length_m: 0.8732}
  - {from: 10, to: 11, length_m: 1.456}
  - {from: 11, to: 13, length_m: 0.8016}
  - {from: 12, to: 14, length_m: 1.0}
  - {from: 13, to: 17, length_m: 0.9014}
  - {from: 9, to: 27, length_m: 1.0}
  - {from: 27, to: 16, length_m: 1.1}
  - {from: 14, to: 15, length_m: 1.5}
  - {from: 14, to: 18, length_m: 1.2}
  - {from: 15, to: 16, length_m: 0.7566}
  - {from: 16, to: 17, length_m: 2.2589}
  - {from: 17, to: 21, length_m: 1.7029}
  - {from: 17, to: 20, length_m: 1.9209}
  - {from: 15, to: 19, length_m: 1.456}
  - {from: 18, to: 19, length_m: 1.118}
  - {from: 18, to: 22, length_m: 1.2}
  - {from: 19, to: 23, length_m: 1.0198}
  - {from: 22, to: 23, length_m: 1.3}
  - {from: 23, to: 24, length_m: 0.9}
  - {from: 24, to: 25, length_m: 1.2}
  - {from: 25, to: 26, length_m: 1.4}
  - {from: 20, to: 25, length_m: 1.005}
  - {from: 20, to: 21, length_m: 1.118}
  - {from: 21, to: 26, length_m: 0.8944}
