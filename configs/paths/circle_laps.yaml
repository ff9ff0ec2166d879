# 70 laps of the built-in circle path (same circle, speed and limits), about 61 min: long enough
# to simulate recordings of different lengths on one path (`--duration`), e.g. for measuring
# how `fednav run`'s memory depends on the recording's length (docs/io.md).
name: circle_laps
circle: {center: [32, 5], radius: 2.5, start_angle_deg: -90, laps: 70}
cruise_speed: 0.3
max_acceleration: 0.25
max_yaw_rate: 0.5
standstill: 6
body_height: 0.1
unevenness_deg: 0.3
