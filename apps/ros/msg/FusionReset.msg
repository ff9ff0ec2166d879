# The main filter's answer after a fusion (fednav/fusion/federation.hpp): sent by the main-filter
# node to every sub-filter node, latched (a sub-filter started again starts from the latest).
uint64 sequence          # 1 at the main filter's start, then one more per fusion
float64 time             # s, the fusion's epoch: an IMU sample's stamp, exactly
NavigationState state    # the fused solution
float64[] covariance     # its covariance P_g, n x n row-major
float64[4] beta          # the information shares, by sub-filter: LiDAR, VO, wheel odometry, GNSS
uint8[4] health          # fusion::Health of each sub-filter as the main filter takes it (1: fused)
bool reset               # true: P_i = P_g / beta_i; false: the mean only moves
