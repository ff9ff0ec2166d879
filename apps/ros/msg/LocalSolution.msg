# A sub-filter's solution after one of its updates (fednav/fusion/federation.hpp): sent by a
# sub-filter node to the main-filter node.
uint8 LIDAR=0
uint8 VISUAL=1
uint8 sub_filter             # fusion::SubFilterKind
float64 time                 # s, the update's epoch: an IMU sample's stamp, exactly
NavigationState state        # its INS corrected by its estimate of the common states
float64[] covariance         # of the common states, n x n row-major (n: 12 or 15, the error model's)
NavigationState prior_state  # the same before the update
float64[] prior_covariance
float64 innovation_ratio     # of its health monitor
float64 innovation_scale
uint8 health                 # fusion::Health: 0 not started, 1 healthy, 2 flagged, 3 probation
uint64 last_reset            # sequence number of the last FusionReset it applied
