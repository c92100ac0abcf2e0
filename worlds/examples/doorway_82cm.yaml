# An 82 cm doorway (the ADA minimum) in a 15 cm wall, no door leaf, an open
# room beyond; the chair 3 m back, centred, facing through.
name: doorway_82cm
seed: 1
layout: doorway
wall: {thickness_m: 0.15, length_m: 8, height_m: 2.4}
doorway: {width_m: 0.82}
beyond: {type: room, depth_m: 4, width_m: 5}
chair: {x_m: -3.0, y_m: 0.0, yaw_deg: 0}
