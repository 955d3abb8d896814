# A gait command for the policy node (docs/INTERFACES.md).
# gait 1..22 selects the paper's repertoire (Table "Repertoire of 22 Representative Gait
# Commands"); gait 0 = custom: translate along heading and/or turn. A custom command with
# translate false and turn 0 is STOP: the phases hold still.

uint8 CUSTOM=0
uint8 FORWARD=1
uint8 BACKWARD=2
uint8 LEFT_LATERAL=3
uint8 RIGHT_LATERAL=4
uint8 CLOCKWISE_ROTATIONAL=5
uint8 COUNTERCLOCKWISE_ROTATIONAL=6
uint8 FORWARD_CLOCKWISE_CURVED=7
uint8 FORWARD_COUNTERCLOCKWISE_CURVED=8
uint8 BACKWARD_CLOCKWISE_CURVED=9
uint8 BACKWARD_COUNTERCLOCKWISE_CURVED=10
uint8 FORWARD_LEFT_DIAGONAL=11
uint8 BACKWARD_LEFT_DIAGONAL=12
uint8 BACKWARD_RIGHT_DIAGONAL=13
uint8 FORWARD_RIGHT_DIAGONAL=14
uint8 FORWARD_LEFT_OBLIQUE_1=15
uint8 BACKWARD_LEFT_OBLIQUE_1=16
uint8 BACKWARD_RIGHT_OBLIQUE_1=17
uint8 FORWARD_RIGHT_OBLIQUE_1=18
uint8 FORWARD_LEFT_OBLIQUE_2=19
uint8 BACKWARD_LEFT_OBLIQUE_2=20
uint8 BACKWARD_RIGHT_OBLIQUE_2=21
uint8 FORWARD_RIGHT_OBLIQUE_2=22

int8 TURN_CLOCKWISE=-1
int8 TURN_NONE=0
int8 TURN_COUNTERCLOCKWISE=1

std_msgs/Header header
uint8 gait        # 1..22 from the repertoire, 0 = custom (fields below)
bool translate    # custom: translate along heading?
float64 heading   # custom: psi* in the body frame [rad]
int8 turn         # custom: -1 clockwise, 0 none, +1 counterclockwise
