# The paper's zigzag path (Table 2), in the open-plan area of the built-in office world
# (also compiled into the program: `--path zigzag`). Start at the first waypoint, end at the last.
name: zigzag
waypoints:
  - {x: 4, y: 4}
  - {x: 8, y: 7.5}
  - {x: 12, y: 3}
  - {x: 16, y: 7.5}
  - {x: 20, y: 3}
  - {x: 24, y: 7.5}
  - {x: 28, y: 3}
corner_radius: 0.6
cruise_speed: 0.4
max_acceleration: 0.25
max_yaw_rate: 0.5
standstill: 6
body_height: 0.1
unevenness_deg: 0.3
