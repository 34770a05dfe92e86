# A long corridor of 48 m with twelve rooms off it: six of 8 m on the south side, six of
# 6 to 10 m on the north side, deeper (4.9 m) than the south ones (3.9 m). Each room has a
# 1 m doorway (floor to ceiling) and some furniture. Larger than the office (48 m x 11 m
# against 20 m x 10 m) and of another shape: a long thin floor whose rooms are reached one
# after the other along one corridor. Written for the exploration benchmark.
#
#   y=11 +------+----------+--------+------+----------+--------+
#        |  N1  |    N2    |   N3   |  N4  |    N5    |   N6   |
#   y=6  +-- ---+---- -----+-- -----+--- --+------ ---+--- ----+
#        |  corridor (start at the west end)                   |
#   y=4  +--- ----+---- ---+-- -----+--- ----+----- --+-- -----+
#        |   S1   |   S2   |   S3   |   S4   |   S5   |   S6   |
#   y=0  +--------+--------+--------+--------+--------+--------+
#       x=0                                                  x=48
name: corridor-12
footprint: {min: [0.0, 0.0], max: [48.0, 11.0]}

materials:
  plaster:          {colour: [235, 232, 225], reflectivity: 0.80}
  concrete:         {colour: [190, 190, 185], reflectivity: 0.60}
  carpet:           {colour: [80, 85, 95], reflectivity: 0.25}
  ceiling_tile:     {colour: [245, 245, 240], reflectivity: 0.85}
  wood:             {colour: [150, 110, 70], reflectivity: 0.45}
  laminate:         {colour: [225, 225, 220], reflectivity: 0.70}
  steel_grey:       {colour: [130, 135, 140], reflectivity: 0.50}
  extinguisher_red: {colour: [200, 20, 20], reflectivity: 0.55}

floor: {height: 0.0, material: carpet}
ceiling: {height: 2.6, material: ceiling_tile}

walls:
  # Outer walls, 0.2 m, their inside faces on the footprint.
  - {name: south, from: [-0.1, -0.1], to: [48.1, -0.1], thickness: 0.2, material: concrete}
  - {name: north, from: [-0.1, 11.1], to: [48.1, 11.1], thickness: 0.2, material: concrete}
  - {name: west, from: [-0.1, -0.1], to: [-0.1, 11.1], thickness: 0.2, material: concrete}
  - {name: east, from: [48.1, -0.1], to: [48.1, 11.1], thickness: 0.2, material: concrete}
  # Corridor walls (the corridor is y 4..6), with one doorway per room.
  - {name: corridor-south-1, from: [0.00, 3.94], to: [1.44, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-2, from: [2.56, 3.94], to: [12.44, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-3, from: [13.56, 3.94], to: [17.94, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-4, from: [19.06, 3.94], to: [28.44, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-5, from: [29.56, 3.94], to: [33.44, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-6, from: [34.56, 3.94], to: [43.94, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-7, from: [45.06, 3.94], to: [48.00, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-north-1, from: [0.00, 6.06], to: [2.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-2, from: [3.56, 6.06], to: [7.94, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-3, from: [9.06, 6.06], to: [20.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-4, from: [21.56, 6.06], to: [26.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-5, from: [27.56, 6.06], to: [36.94, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-6, from: [38.06, 6.06], to: [41.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-7, from: [42.56, 6.06], to: [48.00, 6.06], thickness: 0.12, material: plaster}
  # Partitions between the rooms.
  - {name: partition-s12, from: [8.0, 0.0], to: [8.0, 3.88], thickness: 0.12, material: plaster}
  - {name: partition-s23, from: [16.0, 0.0], to: [16.0, 3.88], thickness: 0.12, material: plaster}
  - {name: partition-s34, from: [24.0, 0.0], to: [24.0, 3.88], thickness: 0.12, material: plaster}
  - {name: partition-s45, from: [32.0, 0.0], to: [32.0, 3.88], thickness: 0.12, material: plaster}
  - {name: partition-s56, from: [40.0, 0.0], to: [40.0, 3.88], thickness: 0.12, material: plaster}
  - {name: partition-n12, from: [6.0, 6.12], to: [6.0, 11.0], thickness: 0.12, material: plaster}
  - {name: partition-n23, from: [16.0, 6.12], to: [16.0, 11.0], thickness: 0.12, material: plaster}
  - {name: partition-n34, from: [24.0, 6.12], to: [24.0, 11.0], thickness: 0.12, material: plaster}
  - {name: partition-n45, from: [30.0, 6.12], to: [30.0, 11.0], thickness: 0.12, material: plaster}
  - {name: partition-n56, from: [40.0, 6.12], to: [40.0, 11.0], thickness: 0.12, material: plaster}

extinguishers:
  - {name: ext-1, base: [10.0, 4.10, 0.30], radius: 0.08, height: 0.55, material: extinguisher_red}
  - {name: ext-2, base: [24.0, 5.90, 0.30], radius: 0.08, height: 0.55, material: extinguisher_red}
  - {name: ext-3, base: [40.0, 4.10, 0.30], radius: 0.08, height: 0.55, material: extinguisher_red}

furniture:
  - {name: desk-s1, centre: [4.0, 1.2], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: cabinet-s1, centre: [7.60, 0.8], size: [0.5, 1.0, 1.9], material: steel_grey}
  - {name: table-s2, centre: [12.0, 2.0], size: [3.0, 1.2, 0.74], material: wood}
  - {name: shelf-s2, centre: [9.5, 0.25], size: [2.0, 0.4, 2.0], material: wood}
  - {name: desk-s3a, centre: [18.0, 1.0], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: desk-s3b, centre: [22.0, 2.2], size: [1.6, 0.8, 0.75], yaw_deg: 20, material: laminate}
  - {name: desk-s4, centre: [28.0, 1.2], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: cabinet-s4, centre: [31.60, 0.8], size: [0.5, 1.0, 1.9], material: steel_grey}
  - {name: table-s5, centre: [36.0, 2.0], size: [3.0, 1.2, 0.74], material: wood}
  - {name: shelf-s5, centre: [33.5, 0.25], size: [2.0, 0.4, 2.0], material: wood}
  - {name: desk-s6a, centre: [42.0, 1.0], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: desk-s6b, centre: [46.0, 2.2], size: [1.6, 0.8, 0.75], yaw_deg: 20, material: laminate}
  - {name: bench-n1, centre: [3.0, 9.0], size: [2.4, 1.0, 0.9], material: steel_grey}
  - {name: cabinet-n1, centre: [0.35, 10.2], size: [0.5, 1.2, 1.9], material: steel_grey}
  - {name: desk-n2, centre: [9.5, 10.3], size: [1.6, 0.8, 0.75], material: wood}
  - {name: crate-n2, centre: [15.0, 8.0], size: [0.6, 0.6, 0.6], yaw_deg: 15, material: wood}
  - {name: bench-n3, centre: [20.0, 9.0], size: [2.4, 1.0, 0.9], material: steel_grey}
  - {name: cabinet-n3, centre: [16.35, 10.2], size: [0.5, 1.2, 1.9], material: steel_grey}
  - {name: desk-n4, centre: [25.5, 10.3], size: [1.6, 0.8, 0.75], material: wood}
  - {name: crate-n4, centre: [29.0, 8.0], size: [0.6, 0.6, 0.6], yaw_deg: 15, material: wood}
  - {name: bench-n5, centre: [35.0, 9.0], size: [2.4, 1.0, 0.9], material: steel_grey}
  - {name: cabinet-n5, centre: [30.35, 10.2], size: [0.5, 1.2, 1.9], material: steel_grey}
  - {name: desk-n6, centre: [42.5, 10.3], size: [1.6, 0.8, 0.75], material: wood}
  - {name: crate-n6, centre: [47.0, 8.0], size: [0.6, 0.6, 0.6], yaw_deg: 15, material: wood}
