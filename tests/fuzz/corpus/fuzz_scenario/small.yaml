world: w.yaml
seed: 7
station_interval: 20.0
pose_noise: {translation_sigma: 0.01, yaw_sigma_deg: 0.5}
odometry: {translation_per_m: 0.02, yaw_deg_per_10m: 1.0, yaw_deg_per_90deg: 1.0, seed: 8}
robots:
  - id: a
    start_offset: 0.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 0.6, y: 5.0, yaw_deg: 0}
      - {x: 2.6, y: 0.6, yaw_deg: 19}
  - id: b
    start_offset: 2.0
    mount: {xyz: [0.2, 0.1, 0.6], rpy_deg: [0, 5, 0]}
    stations:
      - {x: 9.4, y: 5.0, yaw_deg: 180}
      - {x: 9.0, y: 3.3, yaw_deg: 199}
