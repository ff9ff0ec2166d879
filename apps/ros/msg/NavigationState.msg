# An INS state (fednav/ins/ins_state.hpp): the body in the ENU navigation frame.
float64 time            # s, on the time base of the sensors' stamps
float64[3] position     # m
float64[3] velocity     # m/s
float64[4] orientation  # R_nav_body as a quaternion: x, y, z, w
float64[3] accel_bias   # m/s², body axes
float64[3] gyro_bias    # rad/s, body axes
