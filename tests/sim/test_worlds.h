#pragma once
// Small worlds with known geometry for the sim tests.
#include <string>

namespace comap::sim::testing {

// A 10 m x 6 m room (x 0..10, y 0..6), floor 0, ceiling 3, walls 0.2 m outside the
// footprint, a red door in the east wall facing west, a cylinder and a yawed box.
inline const std::string kRoomYaml = R"(name: room
footprint: {min: [0, 0], max: [10, 6]}
materials:
  white: {colour: [250, 250, 250], reflectivity: 0.8}
  grey: {colour: [128, 128, 128], reflectivity: 0.5}
  red: {colour: [200, 0, 0], reflectivity: 0.3}
  dark: {colour: [10, 10, 10], reflectivity: 0.05}
floor: {height: 0.0, material: grey}
ceiling: {height: 3.0, material: white}
walls:
  - {name: south, from: [-0.1, -0.1], to: [10.1, -0.1], thickness: 0.2, material: white}
  - {name: north, from: [-0.1, 6.1], to: [10.1, 6.1], thickness: 0.2, material: white}
  - {name: west, from: [-0.1, -0.1], to: [-0.1, 6.1], thickness: 0.2, material: white}
  - {name: east, from: [10.1, -0.1], to: [10.1, 6.1], thickness: 0.2, material: white}
doors:
  - {name: door-red, centre: [10.1, 3.0], normal: [-1, 0], width: 1.0, height: 2.0,
     wall_thickness: 0.2, material: red, frame_material: white, handle_material: grey}
extinguishers:
  - {name: ext, base: [5.0, 1.0, 0.2], radius: 0.1, height: 0.5, material: red}
furniture:
  - {name: crate, centre: [2.0, 5.0], size: [0.6, 0.4, 0.5], yaw_deg: 30, material: dark}
)";

}  // namespace comap::sim::testing
