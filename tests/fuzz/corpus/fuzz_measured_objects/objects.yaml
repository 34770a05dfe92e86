# Measured objects of the office (labelled examples for comap-sim learn).
objects:
  - {class: door, shape: rectangle, width: 0.9, height: 2.0, bottom: 0.0, colour_rgb: [150, 110, 70], handle: [1.05, 0.07]}
  - {class: fire_extinguisher, shape: oval, width: 0.18, height: 0.5, bottom: 0.6, colour_rgb: [200, 20, 20]}
