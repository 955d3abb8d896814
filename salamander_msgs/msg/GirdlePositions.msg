# Positions of the motion-capture markers at the front and hind girdle origins, world frame [m].
# Published by sim_node (and what a mocap source measures); mocap_node turns it into body_pose.
std_msgs/Header header
geometry_msgs/Point front
geometry_msgs/Point hind
