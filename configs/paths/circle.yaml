# The paper's circle path (Table 3): one counter-clockwise lap that closes on itself, in the east
# part of the open-plan area of the built-in office world (also compiled in: `--path circle`).
name: circle
circle: {center: [32, 5], radius: 2.5, start_angle_deg: -90, laps: 1}
cruise_speed: 0.3
max_acceleration: 0.25
max_yaw_rate: 0.5
standstill: 6
body_height: 0.1
unevenness_deg: 0.3
