# The simulated office team of ./comap demo: one master, three RoSi slaves.
fleet: office
range_noise: 0.005
robots:
  - id: rosi-1
    log: ../../sim/logs/rosi-1.mcap
  - id: rosi-2
    log: ../../sim/logs/rosi-2.mcap
  - id: rosi-3
    log: ../../sim/logs/rosi-3.mcap
