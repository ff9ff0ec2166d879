world: office
seed: 42
duration: 120.5
lidar:
  range_noise: 0.02
  rings: 16
  enabled: true
T_body_lidar: [0.1, 0, 0.3]
cameras:
  - name: cam0
    rate: 30
  - name: cam1
    rate: 15
