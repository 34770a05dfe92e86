models:
  - name: door-red
    class: door
    size: [0.90, 2.05]
    colour: [180, 30, 35]
    size_tolerance: [0.10, 0.10]
    ratio_threshold: 0.15
    chroma_tolerance: 0.07
    brightness_tolerance: 2.3
    distance: [1.9, 8.1]
    max_plane_rms: 0.02
    flush: true
  - name: ext
    class: fire_extinguisher
    size: [0.17, 0.575]
    colour: [200, 20, 20]
    size_tolerance: [0.05, 0.07]
    ratio_threshold: 0.35
    chroma_tolerance: 0.07
    brightness_tolerance: 2.3
    distance: [0.5, 6.0]
    max_plane_rms: 0.035
