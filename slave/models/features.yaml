# Feature models of the learning phase (slave/lib/feature_model.h): what the slave's feature
# extraction accepts as a door or a fire extinguisher. The doors are those of the simulated
# office (sim/worlds/office.yaml): leaf size and leaf colour per door material; the frame
# around a leaf is not part of the leaf, and a door is flush (set into its wall, so a
# door-sized cabinet of a door's colour is not taken for one). Colours are RGB under neutral
# light; matching uses chromaticity and a brightness ratio, so shading and dim light match.
models:
  # Doors: 0.9 x 2.05 m leaves (door-a, door-b, door-c, door-d2), the 1.0 x 2.1 m yellow
  # lab door (door-d1) and the 1.1 x 2.1 m grey exit. Accepted between 2 and 8 m, with 10 cm
  # of margin on the measured sensor-to-centre distance (a door centre 8 m away on the floor
  # plan is 8.01 m from a sensor 0.6 m above the floor; the range noise is 5 mm).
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
  - name: door-blue
    class: door
    size: [0.90, 2.05]
    colour: [30, 70, 170]
    size_tolerance: [0.10, 0.10]
    ratio_threshold: 0.15
    chroma_tolerance: 0.07
    brightness_tolerance: 2.3
    distance: [1.9, 8.1]
    max_plane_rms: 0.02
    flush: true
  - name: door-green
    class: door
    size: [0.90, 2.05]
    colour: [40, 140, 70]
    size_tolerance: [0.10, 0.10]
    ratio_threshold: 0.15
    chroma_tolerance: 0.07
    brightness_tolerance: 2.3
    distance: [1.9, 8.1]
    max_plane_rms: 0.02
    flush: true
  - name: door-yellow
    class: door
    size: [1.00, 2.10]
    colour: [220, 190, 40]
    size_tolerance: [0.10, 0.10]
    ratio_threshold: 0.15
    chroma_tolerance: 0.07
    brightness_tolerance: 2.3
    distance: [1.9, 8.1]
    max_plane_rms: 0.02
    flush: true
  - name: door-grey
    class: door
    size: [1.10, 2.10]
    colour: [160, 160, 165]
    size_tolerance: [0.10, 0.10]
    ratio_threshold: 0.15
    chroma_tolerance: 0.04
    brightness_tolerance: 1.6
    distance: [1.9, 8.1]
    max_plane_rms: 0.02
    flush: true
  # The red extinguishers: cylinders of 0.16-0.18 m diameter, 0.55-0.60 m tall. The plane fit
  # of a cylinder's front half leaves about 0.22 r rms.
  - name: fire-extinguisher
    class: fire_extinguisher
    size: [0.17, 0.575]
    colour: [200, 20, 20]
    size_tolerance: [0.05, 0.07]
    ratio_threshold: 0.35
    chroma_tolerance: 0.07
    brightness_tolerance: 2.3
    distance: [0.5, 6.0]
    max_plane_rms: 0.035
