# comap landmark knowledge, learned across buildings: comap-sim learn --world-seeds 100-105 --frames 24
# (tuning worlds; scores are taken on worlds 1000 and up). A test relearns it and compares.
min_visibility: 0.75
classes:
  - name: door
    shape: rectangle
    examples: 98
    size_mean: [0.94143, 2.1208]
    size_min: [0.6992, 1.794]
    size_max: [1.3176, 2.43]
    bottom_height: [-0.08, 0.08]
    min_fill: 0.5
    handle: ~
    colours: any
  - name: fire_extinguisher
    shape: cylinder
    examples: 53
    size_mean: [0.15811, 0.51377]
    size_min: [0.1104, 0.322]
    size_max: [0.216, 0.7452]
    bottom_height: [-0.08, 1.18]
    min_fill: 0.65714
    handle: ~
    colours:
      - {hsv: [2.38973761, 224.365051, 133.400269], achromatic: false, hue_tolerance: 14.2278738, saturation: [173.24, 255], value: [19.266, 255], count: 53}
