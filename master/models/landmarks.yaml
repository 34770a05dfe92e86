# comap landmark knowledge: per-class size and colour models from learning
min_visibility: 0.75
classes:
  - name: door
    shape: rectangle
    examples: 139
    size_mean: [0.95252, 2.068]
    size_min: [0.828, 1.886]
    size_max: [1.188, 2.268]
    bottom_height: [-0.08, 0.08]
    min_fill: 0.70983
    handle: [1.05, 0.12]
    colours:
      - {hsv: [222.166901, 201.733841, 97.821228], achromatic: false, hue_tolerance: 10, saturation: [156.1, 240.37], value: [12.184, 255], count: 44}
      - {hsv: [0, 13.0972424, 117.538559], achromatic: true, hue_tolerance: 10, saturation: [0, 43.142], value: [40.258, 255], count: 11}
      - {hsv: [135.357391, 176.252655, 91.3074036], achromatic: false, hue_tolerance: 14.0287886, saturation: [129.46, 211.74], value: [24.637, 255], count: 22}
      - {hsv: [46.8254776, 213.586472, 145.576874], achromatic: false, hue_tolerance: 10, saturation: [176.47, 250.93], value: [40.063, 255], count: 27}
      - {hsv: [29.6305466, 46.7637672, 109.90966], achromatic: false, hue_tolerance: 10, saturation: [16.392, 77.115], value: [27.207, 255], count: 12}
      - {hsv: [358.838928, 213.356735, 133.256073], achromatic: false, hue_tolerance: 10, saturation: [179.07, 249.97], value: [32.225, 255], count: 23}
  - name: fire_extinguisher
    shape: cylinder
    examples: 97
    size_mean: [0.16289, 0.55722]
    size_min: [0.1472, 0.506]
    size_max: [0.1944, 0.648]
    bottom_height: [-0.08, 0.38]
    min_fill: 0.7254
    handle: ~
    colours:
      - {hsv: [0.281047553, 227.852264, 123.004219], achromatic: false, hue_tolerance: 10, saturation: [175.39, 255], value: [14.639, 255], count: 97}
