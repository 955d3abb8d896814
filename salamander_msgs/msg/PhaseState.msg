# State of the trajectory generator, body-part order LF, LH, RF, RH, S.
uint8 MODE_STAND=0   # rest posture, phases frozen (safe start, before the first gait command)
uint8 MODE_WALK=1    # phases integrate the commanded velocities
uint8 MODE_HOLD=2    # phase velocities stale or zero: phases ramp to rest and hold

std_msgs/Header header
uint8 mode
float64[5] phase     # [0, 2*pi)
float64[5] omega     # velocity applied in the last integration step [rad/s]
