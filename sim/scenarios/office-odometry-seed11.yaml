# The shipped office (office.yaml) with another odometry seed: scored on, never tuned on (the
# mapping's options were chosen on office.yaml's seed). Record its logs with comap-sim record.
# Three RoSi slaves map the office floor (sim/worlds/office.yaml). Each robot visits its
# stations in order and takes one half-turn range image (120 x 400) at each; together the
# 22 stations look at every room and the whole corridor. The sensor sits 0.2 m ahead of and
# 0.6 m above the robot origin, optical axis = robot forward. Yaw: degrees, counter-clockwise
# from the world x axis (east).
world: ../worlds/office.yaml
seed: 20240611
station_interval: 20.0
pose_noise: {translation_sigma: 0.0, yaw_sigma_deg: 0.0}
# Each robot drives from station to station (turn, straight segment, turn) and logs the pose
# its wheels integrated, with the growing covariance (sim/lib/wheel_odometry.h); the truth
# is unchanged. 1-sigma: 2 % of the distance driven, 1 deg of yaw per 10 m driven and per
# 90 deg turned. The master registers the scans (office-exact.yaml: the true poses).
odometry: {translation_per_m: 0.02, yaw_deg_per_10m: 1.0, yaw_deg_per_90deg: 1.0, seed: 11}

robots:
  # In each room the stations stand near the four corners, each looking across the room to
  # the opposite corner; the corridor is scanned from both ends and from its middle.
  - id: rosi-1  # west: corridor, room A (meeting), room C (office)
    start_offset: 0.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 0.6, y: 5.0, yaw_deg: 0}
      - {x: 0.6, y: 0.6, yaw_deg: 19}
      - {x: 0.7, y: 3.4, yaw_deg: -20}
      - {x: 9.3, y: 0.6, yaw_deg: 160}
      - {x: 9.3, y: 3.3, yaw_deg: 199}
      - {x: 6.5, y: 5.0, yaw_deg: 180}
      - {x: 7.3, y: 6.7, yaw_deg: 155}
      - {x: 7.0, y: 9.5, yaw_deg: 206}
  - id: rosi-2  # east: corridor, room B (open office), room D (lab)
    start_offset: 2.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 19.4, y: 5.0, yaw_deg: 180}
      - {x: 19.0, y: 3.3, yaw_deg: 199}
      - {x: 19.3, y: 0.6, yaw_deg: 160}
      - {x: 10.7, y: 0.6, yaw_deg: 19}
      - {x: 10.7, y: 3.3, yaw_deg: -20}
      - {x: 13.0, y: 5.0, yaw_deg: 180}
      - {x: 19.3, y: 6.7, yaw_deg: 164}
  - id: rosi-3  # middle: corridor, room C, room D
    start_offset: 4.0
    mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}
    stations:
      - {x: 7.0, y: 5.0, yaw_deg: 0}
      - {x: 0.6, y: 6.7, yaw_deg: 24}
      - {x: 0.6, y: 9.5, yaw_deg: -25}
      - {x: 13.5, y: 5.0, yaw_deg: 0}
      - {x: 8.7, y: 6.7, yaw_deg: 16}
      - {x: 8.7, y: 9.4, yaw_deg: -16}
      - {x: 19.3, y: 9.4, yaw_deg: 196}
