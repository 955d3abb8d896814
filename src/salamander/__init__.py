"""Core library of the salamander gait-learning project (ROS-free).

Everything that training and deployment share lives here, so the simulator used for training and
the ROS 2 graph used on the robot run the same code.
"""
