# comap landmark knowledge: per-class size and colour models from learning
min_visibility: 0.75
classes:
  - name: door
    shape: rectangle
    examples: 140
    size_mean: [0.95214, 2.0679]
    size_min: [0.828, 1.886]
    size_max: [1.188, 2.268]
    bottom_height: [-0.08, 0.08]
    min_fill: 0.73602
    handle: [1.05, 0.12]
    colours:
      - {hsv: [222.187836, 200.753326, 97.9782257], achromatic: false, hue_tolerance: 10, saturation: [148.44, 240.23], value: [12.187, 255], count: 44}
      - {hsv: [0, 13.0937033, 117.472702], achromatic: true, hue_tolerance: 10, saturation: [0, 43.137], value: [40.262, 255], count: 11}
      - {hsv: [134.958023, 174.679443, 91.3475266], achromatic: false, hue_tolerance: 13.7090063, saturation: [128.99, 211.69], value: [23.947, 255], count: 23}
      - {hsv: [46.8254662, 213.548965, 145.866135], achromatic: false, hue_tolerance: 10, saturation: [176.4, 250.97], value: [39.955, 255], count: 27}
      - {hsv: [29.6280994, 46.7521133, 109.893539], achromatic: false, hue_tolerance: 10, saturation: [16.39, 77.089], value: [27.212, 255], count: 12}
      - {hsv: [358.834259, 213.438629, 133.253113], achromatic: false, hue_tolerance: 10, saturation: [179.56, 250.01], value: [32.238, 255], count: 23}
  - name: fire_extinguisher
    shape: cylinder
    examples: 94
    size_mean: [0.16298, 0.55745]
    size_min: [0.1472, 0.506]
    size_max: [0.1944, 0.648]
    bottom_height: [-0.08, 0.38]
    min_fill: 0.7449
    handle: ~
    colours:
      - {hsv: [0.285755336, 228.220795, 122.58725], achromatic: false, hue_tolerance: 10, saturation: [174.72, 255], value: [14.587, 255], count: 94}
