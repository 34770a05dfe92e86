# The shipped office (office.yaml) with its five room doors open: the same floor plan,
# furniture, extinguishers and decals, but the corridor walls have a 1 m doorway (floor to
# ceiling) where office.yaml has a closed door, so a robot can drive into the rooms. The exit
# door in the west wall stays closed. The exploration benchmark (comap-sim explore) runs here:
# a robot cannot open a door.
#
#   y=10 +-----------------+------------------------------+
#        |  room C: office |  room D: lab                 |
#        |                 |                              |
#   y=6  +------ ----------+------ ------------- ---------+
#  exit  |  corridor                                      |
#   y=4  +------ ----------------+-------- ---------------+
#        |  room A: meeting      |  room B: open office   |
#   y=0  +-----------------------+------------------------+
#       x=0                    x=10                      x=20
name: office-open
footprint: {min: [0.0, 0.0], max: [20.0, 10.0]}

materials:
  plaster:          {colour: [235, 232, 225], reflectivity: 0.80}
  concrete:         {colour: [190, 190, 185], reflectivity: 0.60}
  carpet:           {colour: [80, 85, 95], reflectivity: 0.25}
  ceiling_tile:     {colour: [245, 245, 240], reflectivity: 0.85}
  wood:             {colour: [150, 110, 70], reflectivity: 0.45}
  laminate:         {colour: [225, 225, 220], reflectivity: 0.70}
  steel_grey:       {colour: [130, 135, 140], reflectivity: 0.50}
  black_plastic:    {colour: [35, 35, 38], reflectivity: 0.06}
  door_red:         {colour: [180, 30, 35], reflectivity: 0.35}
  door_blue:        {colour: [30, 70, 170], reflectivity: 0.30}
  door_green:       {colour: [40, 140, 70], reflectivity: 0.35}
  door_yellow:      {colour: [220, 190, 40], reflectivity: 0.60}
  door_grey:        {colour: [160, 160, 165], reflectivity: 0.50}
  frame_white:      {colour: [240, 240, 240], reflectivity: 0.80}
  frame_dark:       {colour: [60, 60, 60], reflectivity: 0.20}
  steel:            {colour: [200, 200, 205], reflectivity: 0.90}
  extinguisher_red: {colour: [200, 20, 20], reflectivity: 0.55}
  bin_red:          {colour: [190, 30, 28], reflectivity: 0.45}
  poster_red:       {colour: [172, 44, 50], reflectivity: 0.40}
  poster_blue:      {colour: [45, 80, 165], reflectivity: 0.35}
  sign_red:         {colour: [205, 35, 30], reflectivity: 0.45}
  glass:            {colour: [205, 222, 242], reflectivity: 0.10}

floor: {height: 0.0, material: carpet}
ceiling: {height: 2.6, material: ceiling_tile}

walls:
  # Outer walls, 0.2 m, their inside faces on the footprint.
  - {name: south, from: [-0.1, -0.1], to: [20.1, -0.1], thickness: 0.2, material: concrete}
  - {name: north, from: [-0.1, 10.1], to: [20.1, 10.1], thickness: 0.2, material: concrete}
  - {name: west, from: [-0.1, -0.1], to: [-0.1, 10.1], thickness: 0.2, material: concrete}
  - {name: east, from: [20.1, -0.1], to: [20.1, 10.1], thickness: 0.2, material: concrete}
  # Corridor walls, 0.12 m: the corridor is y 4..6.
  - {name: corridor-south-1, from: [0.00, 3.94], to: [4.44, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-2, from: [5.56, 3.94], to: [14.44, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-south-3, from: [15.56, 3.94], to: [20.00, 3.94], thickness: 0.12, material: plaster}
  - {name: corridor-north-1, from: [0.00, 6.06], to: [3.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-2, from: [4.56, 6.06], to: [12.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-3, from: [13.56, 6.06], to: [17.44, 6.06], thickness: 0.12, material: plaster}
  - {name: corridor-north-4, from: [18.56, 6.06], to: [20.00, 6.06], thickness: 0.12, material: plaster}
  # Partitions between the rooms.
  - {name: partition-ab, from: [10.0, 0.0], to: [10.0, 3.88], thickness: 0.12, material: plaster}
  - {name: partition-cd, from: [8.0, 6.12], to: [8.0, 10.0], thickness: 0.12, material: plaster}

doors:
  # The exit to the outside stays closed; the room doors are open doorways.
  - {name: exit, centre: [-0.1, 5.0], normal: [1, 0], width: 1.1, height: 2.1,
     wall_thickness: 0.2, handle: right, material: door_grey, frame_material: frame_dark,
     handle_material: steel}

extinguishers:
  # Wall-mounted in the corridor (2 cm off the wall), one standing in room B.
  - {name: ext-1, base: [2.5, 4.10, 0.30], radius: 0.08, height: 0.55, material: extinguisher_red}
  - {name: ext-2, base: [10.0, 5.90, 0.30], radius: 0.08, height: 0.55, material: extinguisher_red}
  - {name: ext-3, base: [17.0, 4.10, 0.30], radius: 0.08, height: 0.55, material: extinguisher_red}
  - {name: ext-4, base: [19.88, 0.8], radius: 0.09, height: 0.60, material: extinguisher_red}

furniture:
  # Room A: meeting room.
  - {name: meeting-table, centre: [5.0, 1.8], size: [3.0, 1.2, 0.74], material: wood}
  - {name: cabinet-a, centre: [0.25, 2.5], size: [0.45, 1.0, 1.9], material: steel_grey}
  # Room B: open office.
  - {name: desk-b1, centre: [12.5, 1.0], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: desk-b2, centre: [15.0, 1.0], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: desk-b3, centre: [17.5, 2.2], size: [1.6, 0.8, 0.75], yaw_deg: 25, material: laminate}
  - {name: cabinet-b, centre: [19.7, 3.2], size: [0.5, 1.0, 1.2], material: steel_grey}
  # Room C: office.
  - {name: desk-c, centre: [2.0, 9.2], size: [1.6, 0.8, 0.75], material: wood}
  - {name: cabinet-c, centre: [7.6, 8.5], size: [0.6, 1.2, 1.9], material: steel_grey}
  - {name: shelf-c, centre: [4.5, 9.75], size: [2.0, 0.4, 2.0], material: wood}
  # Room D: lab.
  - {name: workbench-d, centre: [12.0, 8.5], size: [2.4, 1.0, 0.9], material: steel_grey}
  - {name: cabinet-d, centre: [19.7, 8.0], size: [0.5, 1.2, 1.9], material: steel_grey}
  - {name: desk-d, centre: [16.0, 9.3], size: [1.6, 0.8, 0.75], material: laminate}
  - {name: crate-d, centre: [10.0, 9.5], size: [0.6, 0.6, 0.6], yaw_deg: 15, material: black_plastic}
  # Distractors: a door-sized locker in a door colour, red bins (short, wide cylinders).
  - {name: locker-corridor, centre: [8.8, 5.775], size: [0.9, 0.45, 2.0], material: door_green}
  - {name: bin-corridor, shape: cylinder, centre: [6.25, 4.20], radius: 0.17, height: 0.45,
     material: bin_red}
  - {name: bin-b, shape: cylinder, centre: [18.6, 0.35], radius: 0.17, height: 0.45,
     material: bin_red}

decals:
  # Door-coloured posters, a red fire-safety sign above ext-1, windows in the outer walls.
  - {name: poster-corridor, type: poster, centre: [6.2, 6.0, 1.45], normal: [0, -1],
     size: [0.6, 0.85], material: poster_red}
  - {name: poster-b, type: poster, centre: [17.0, 3.88, 1.4], normal: [0, -1], size: [0.7, 1.0],
     material: poster_blue}
  - {name: sign-ext-1, type: poster, centre: [2.5, 4.0, 1.2], normal: [0, 1], size: [0.22, 0.28],
     material: sign_red}
  - {name: window-a, type: window, centre: [0.0, 1.2, 1.5], normal: [1, 0], size: [1.4, 1.2],
     material: glass, frame_material: frame_white}
  - {name: window-b, type: window, centre: [20.0, 1.6, 1.5], normal: [-1, 0], size: [1.4, 1.2],
     material: glass, frame_material: frame_white}
  - {name: window-c, type: window, centre: [0.0, 8.0, 1.5], normal: [1, 0], size: [1.2, 1.2],
     material: glass, frame_material: frame_white}
  - {name: window-d, type: window, centre: [20.0, 9.25, 1.5], normal: [-1, 0], size: [1.0, 1.2],
     material: glass, frame_material: frame_white}
  - {name: window-b-south, type: window, centre: [15.5, 0.0, 1.5], normal: [0, 1],
     size: [1.4, 1.2], material: glass, frame_material: frame_white}
  - {name: window-corridor, type: window, centre: [20.0, 5.0, 1.5], normal: [-1, 0],
     size: [1.0, 1.3], material: glass, frame_material: frame_white}
