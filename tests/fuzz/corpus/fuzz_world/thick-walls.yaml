name: s
footprint: {min: [0, 0], max: [4, 3]}
materials:
  p: {colour: [235, 232, 225], reflectivity: 0.8}
  r: {colour: [180, 30, 35], reflectivity: 0.35}
floor: {height: 0, material: p}
ceiling: {height: 2.6, material: p}
walls:
  - {name: s, from: [-0.1, -0.9], to: [4.1, -0.1], thickness: 812, material: p}
  - {name: n, from: [-0.1, 3.1], to: [4.1, 3.1], thickness: 0.2, material: p}
  - {name: c, from: [2, 0], to: [2, 3], thickness: 0.12, height: 2, material: p}
doors:
  - {name: e, centre: [1, 3.06], normal: [0, -1], width: 0.9, height: 2.05,
     wall_thickness: 0.12, handle: left, material: r, frame_material: p, handle_material: p}
extinguishers:
  - {name: e, base: [0.5, 0.2, 0.3], radius: 0.08, height: 0.55, material: r}
furniture:
  - {name: t, centre: [3, 1], size: [1, 0.6, 0.7], yaw_deg: 20, material: p}
  - {name: b, shape: cylinder, centre: [3.5, 2.5], radius: 0.17, height: 0.45, material: r}
decals:
  - {name: o, type: poster, centre: [1, 0, 1.4], normal: [0, 1], size: [0.6, 0.8], material: r}
  - {name: w, type: window, centre: [3, 3, 1.5], normal: [0, -1], size: [1, 1],
     material: p, frame_material: p}
