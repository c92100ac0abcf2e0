# A 0.95 m doorway with a hinged door swung in (away from the chair) to 100 deg, a
# room beyond with a table, a dark bin and a file cabinet beside the approach, and a
# pedestrian crossing the room. Used for the README's render pictures.
name: hinged_door
seed: 7
layout: doorway
wall: {thickness_m: 0.15, length_m: 8, height_m: 2.4, material: matte}
doorway: {width_m: 0.95}
door: {type: hinged, hinge: left, swing: in, open_angle_deg: 100, material: specular}
beyond: {type: room, depth_m: 4, width_m: 5}
clutter:
  - {type: bin, pose: [-0.6, -0.9, 0], material: dark}
  - {type: file_cabinet, pose: [-0.45, 1.2, 0]}
  - {type: table, pose: [2.4, -1.0, 20]}
pedestrians:
  - {speed_mps: 1.0, start_time_s: 0, path_m: [[2.0, 2.0], [2.0, -2.0]]}
chair: {x_m: -2.0, y_m: 0.15, yaw_deg: 5}
