# The paper's zigzag path (Table 2), in the open-plan area of the built-in office world
# (also compiled into the program: `--path zigzag`). Start at the first waypoint, end at the last.
# Six zigzag legs across the open-plan area, then north through the east opening into the corridor
# and west into its featureless stretch (x = 10..24.5 m: plain walls, plain floor), where it ends:
# about 12 s of driving there (and the final standstill), for the degeneracy handling downstream.
name: zigzag
waypoints:
  - {x: 4, y: 4}
  - {x: 8, y: 7.5}
  - {x: 12, y: 3}
  - {x: 16, y: 7.5}
  - {x: 20, y: 3}
  - {x: 24, y: 7.5}
  - {x: 28, y: 3}
  - {x: 31.5, y: 7}
  - {x: 31.5, y: 11.25}
  - {x: 20, y: 11.25}
corner_radius: 0.6
cruise_speed: 0.4
max_acceleration: 0.25
max_yaw_rate: 0.5
standstill: 6
body_height: 0.1
unevenness_deg: 0.3
