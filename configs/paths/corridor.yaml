# An example waypoint path (a file, not built in): from the open-plan area through the west opening
# into the corridor, along its featureless stretch (x = 10..24.5 m), and back out through the east
# opening. `fednav simulate --world office --path configs/paths/corridor.yaml ...`
name: corridor
waypoints:
  - {x: 3.5, y: 7}
  - {x: 3.5, y: 11.25}
  - {x: 31.5, y: 11.25}
  - {x: 31.5, y: 7}
corner_radius: 0.8
cruise_speed: 0.5
standstill: 6
