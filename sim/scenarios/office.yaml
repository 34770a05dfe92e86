# Three RoSi slaves map the office floor (sim/worlds/office.yaml). Each robot visits its
# stations in order and takes one half-turn range image (120 x 400) at each; together the
# 22 stations look at every room and the whole corridor. The sensor sits 0.2 m ahead of and
# 0.6 m above the robot origin, optical axis = robot forward. Yaw: degrees, counter-clockwise
# from the world x axis (east).
world: ../worlds/office.yaml
seed: 20240611
station_interval: 20.0
pose_noise: {translation_sigma: 0.0, yaw_sigma_deg: 0.0}

robots:
  - id: rosi-1  # west: corridor, room A (meeting), room C (office)
    start_offset: 0.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 0.6, y: 5.0, yaw_deg: 0}
      - {x: 0.8, y: 1.0, yaw_deg: 15}
      - {x: 2.0, y: 0.5, yaw_deg: 70}
      - {x: 8.0, y: 3.3, yaw_deg: -110}
      - {x: 9.2, y: 2.9, yaw_deg: 195}
      - {x: 6.5, y: 5.0, yaw_deg: 180}
      - {x: 4.0, y: 9.2, yaw_deg: -90}
      - {x: 4.0, y: 6.6, yaw_deg: 90}
  - id: rosi-2  # east: corridor, room B (open office), room D (lab)
    start_offset: 2.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 19.4, y: 5.0, yaw_deg: 180}
      - {x: 19.2, y: 1.5, yaw_deg: 170}
      - {x: 16.0, y: 3.4, yaw_deg: -100}
      - {x: 13.8, y: 0.5, yaw_deg: 80}
      - {x: 10.8, y: 2.8, yaw_deg: -15}
      - {x: 13.0, y: 5.0, yaw_deg: 180}
      - {x: 19.2, y: 6.8, yaw_deg: 175}
  - id: rosi-3  # middle: corridor, room C, room D
    start_offset: 4.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 7.0, y: 5.0, yaw_deg: 0}
      - {x: 0.7, y: 7.0, yaw_deg: 20}
      - {x: 6.8, y: 9.6, yaw_deg: 200}
      - {x: 13.5, y: 5.0, yaw_deg: 0}
      - {x: 8.8, y: 8.8, yaw_deg: -10}
      - {x: 14.0, y: 6.6, yaw_deg: 80}
      - {x: 17.5, y: 9.5, yaw_deg: -100}
