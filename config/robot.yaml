# Physics of the robot model shared by training, evaluation and the sim node.
# The paper tunes ground friction, mass distribution and the servo PD gains for sim-to-real
# transfer; identify them on the real robot and set them here (sim-to-real tuning).
scene: scene.xml          # relative to the salamander package's model/ folder, or absolute
timestep: 0.005           # [s]; must divide the 0.1 s control period (20 substeps)
ground_friction: 1.0      # sliding friction of the floor (MuJoCo takes the max with the robot's)
mass_scale: 1.0           # scales every body's mass and inertia
servo:                    # XW540-T260 as a MuJoCo position servo
  kp: 40.0                # [N m / rad]
  kv: 0.0                 # [N m s / rad] actuator derivative gain
  damping: 1.5            # [N m s / rad] joint damping (back-EMF and gear losses)
  armature: 0.08          # [kg m^2] reflected rotor inertia
  frictionloss: 0.05      # [N m] dry friction of the gear train
  force_limit: 9.5        # [N m] stall torque at 12 V
targets:                  # deployment safety envelope for joint targets
  margin: 0.05            # [rad] allowed beyond the trajectory generator's bounds
  max_rate: 1.5           # [rad/s] rate limit (the TG itself moves at most 0.41 rad/s)
