# Phase velocities commanded by the policy, body-part order LF, LH, RF, RH, S [rad/s].
# Already mapped and clipped to [-pi/2, pi/2]; the stamp tells the TG node how fresh it is.
std_msgs/Header header
float64[5] omega
