<!--
Salamander-like robot: 3-joint spine bending in the horizontal plane, four 3-joint legs,
fifteen Dynamixel XW540-T260 position servos (185 g, 9.5 N m stall at 12 V, datasheet).

Geometry (metres), exactly mirror symmetric front-back (x -> -x) and left-right (y -> -y):
  body origin      midway between the girdles, on joint s_2 (x = 0)
  spine joints     s_1 at x = +0.09, s_2 at 0, s_3 at -0.09, all about the vertical
  girdles          front_girdle at x = +0.18, hind_girdle at x = -0.18 (marker origins)
  hips             y = +-0.06 from the girdle axis
  leg links        hip bracket 0.035 (joint 1 -> joint 2), thigh 0.08 (joint 2 -> joint 3),
                   shank 0.12 (joint 3 -> foot), foot sphere radius 0.016
Leg joints: joint 1 swings the leg fore-aft about the vertical, joint 2 lifts it about the
fore-aft axis (positive = up; the TG's 31 deg offset makes the stance posture), joint 3 swings the
shank fore-aft about the thigh axis. Axes: left legs j1 +z, j2 +x, j3 +y; right legs j1 -z,
j2 -x, j3 +y, so that under the left-right reflection g2 left and right legs have equal angles;
front and hind legs of one side share axes, so under the front-back reflection g1 joints 1 and 3
change sign and joint 2 does not (paper, Table "Symmetry transformations"). The spine angle is
always "hind-ward segment relative to front-ward segment about +z": s_2 and s_3 rotate their child
(hind-ward), s_1 rotates its child (the front girdle) and therefore has axis -z. Under g1 the
spine keeps its angles in reversed order (s_1 <-> s_3), under g2 it changes sign.

Masses (kg): each girdle 0.705 = 3 servos (its spine joint and two hip joints 1) + 0.15 frame;
each spine segment 0.29 = half the s_2 servo + 0.1 frame + 0.1 electronics; hip bracket 0.20
(servo of joint 2 + bracket); thigh 0.22 (servo of joint 3 + link); shank 0.06 (printed link and
foot). Total 3.91 kg, about 2.8 kg of it the fifteen servos. Inertias follow from the geoms.
The free joint sits on spine_front; physics does not depend on that choice.

Actuators: MuJoCo position servos. Gains, force range (stall torque), armature, damping and
friction loss are set in the classes below to values in the range that system-identified
Dynamixel models use (MuJoCo Menagerie: Robotis OP3 with XM430 kp 21.1, damping 1.084, armature
0.045, frictionloss 0.03; the XW540's larger motor and 260.6:1 gear give a larger reflected
inertia and friction). config/robot.yaml overrides them at load time (sim-to-real tuning).
-->
<mujoco model="salamander">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="servo">
      <joint type="hinge" armature="0.08" damping="1.5" frictionloss="0.05" range="-1.2 1.2"/>
      <position kp="40" forcerange="-9.5 9.5" ctrlrange="-1.2 1.2"/>
    </default>
    <default class="body">
      <geom contype="0" conaffinity="1" condim="3" friction="0.1 0.005 0.0001" rgba="0.25 0.45 0.7 1"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" mass="0" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <worldbody>
    <body name="spine_front" pos="0 0 0.09" childclass="body">
      <freejoint name="root"/>
      <geom name="spine_front" type="capsule" fromto="0 0 0 0.09 0 0" size="0.025" mass="0.29"/>

      <body name="front_girdle" pos="0.18 0 0">
        <joint name="s_1" class="servo" pos="-0.09 0 0" axis="0 0 -1"/>
        <geom name="front_girdle" type="capsule" fromto="-0.09 0 0 0.06 0 0" size="0.03" mass="0.705"/>
        <site name="front_marker" pos="0 0 0.03" size="0.008"/>

        <body name="lf_hip" pos="0 0.06 0">
          <joint name="lf_1" class="servo" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 0 0 0.035 0" size="0.02" mass="0.2"/>
          <body name="lf_thigh" pos="0 0.035 0">
            <joint name="lf_2" class="servo" axis="1 0 0"/>
            <geom type="capsule" fromto="0 0 0 0 0.08 0" size="0.018" mass="0.22"/>
            <body name="lf_shank" pos="0 0.08 0">
              <joint name="lf_3" class="servo" axis="0 1 0"/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.012" mass="0.05"/>
              <geom name="lf_foot" type="sphere" pos="0 0 -0.12" size="0.016" mass="0.01"/>
            </body>
          </body>
        </body>

        <body name="rf_hip" pos="0 -0.06 0">
          <joint name="rf_1" class="servo" axis="0 0 -1"/>
          <geom type="capsule" fromto="0 0 0 0 -0.035 0" size="0.02" mass="0.2"/>
          <body name="rf_thigh" pos="0 -0.035 0">
            <joint name="rf_2" class="servo" axis="-1 0 0"/>
            <geom type="capsule" fromto="0 0 0 0 -0.08 0" size="0.018" mass="0.22"/>
            <body name="rf_shank" pos="0 -0.08 0">
              <joint name="rf_3" class="servo" axis="0 1 0"/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.012" mass="0.05"/>
              <geom name="rf_foot" type="sphere" pos="0 0 -0.12" size="0.016" mass="0.01"/>
            </body>
          </body>
        </body>
      </body>

      <body name="spine_hind" pos="0 0 0">
        <joint name="s_2" class="servo" axis="0 0 1"/>
        <geom name="spine_hind" type="capsule" fromto="0 0 0 -0.09 0 0" size="0.025" mass="0.29"/>

        <body name="hind_girdle" pos="-0.18 0 0">
          <joint name="s_3" class="servo" pos="0.09 0 0" axis="0 0 1"/>
          <geom name="hind_girdle" type="capsule" fromto="0.09 0 0 -0.06 0 0" size="0.03" mass="0.705"/>
          <site name="hind_marker" pos="0 0 0.03" size="0.008"/>

          <body name="lh_hip" pos="0 0.06 0">
            <joint name="lh_1" class="servo" axis="0 0 1"/>
            <geom type="capsule" fromto="0 0 0 0 0.035 0" size="0.02" mass="0.2"/>
            <body name="lh_thigh" pos="0 0.035 0">
              <joint name="lh_2" class="servo" axis="1 0 0"/>
              <geom type="capsule" fromto="0 0 0 0 0.08 0" size="0.018" mass="0.22"/>
              <body name="lh_shank" pos="0 0.08 0">
                <joint name="lh_3" class="servo" axis="0 1 0"/>
                <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.012" mass="0.05"/>
                <geom name="lh_foot" type="sphere" pos="0 0 -0.12" size="0.016" mass="0.01"/>
              </body>
            </body>
          </body>

          <body name="rh_hip" pos="0 -0.06 0">
            <joint name="rh_1" class="servo" axis="0 0 -1"/>
            <geom type="capsule" fromto="0 0 0 0 -0.035 0" size="0.02" mass="0.2"/>
            <body name="rh_thigh" pos="0 -0.035 0">
              <joint name="rh_2" class="servo" axis="-1 0 0"/>
              <geom type="capsule" fromto="0 0 0 0 -0.08 0" size="0.018" mass="0.22"/>
              <body name="rh_shank" pos="0 -0.08 0">
                <joint name="rh_3" class="servo" axis="0 1 0"/>
                <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.012" mass="0.05"/>
                <geom name="rh_foot" type="sphere" pos="0 0 -0.12" size="0.016" mass="0.01"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="lf_1" joint="lf_1" class="servo"/>
    <position name="lf_2" joint="lf_2" class="servo"/>
    <position name="lf_3" joint="lf_3" class="servo"/>
    <position name="lh_1" joint="lh_1" class="servo"/>
    <position name="lh_2" joint="lh_2" class="servo"/>
    <position name="lh_3" joint="lh_3" class="servo"/>
    <position name="rf_1" joint="rf_1" class="servo"/>
    <position name="rf_2" joint="rf_2" class="servo"/>
    <position name="rf_3" joint="rf_3" class="servo"/>
    <position name="rh_1" joint="rh_1" class="servo"/>
    <position name="rh_2" joint="rh_2" class="servo"/>
    <position name="rh_3" joint="rh_3" class="servo"/>
    <position name="s_1" joint="s_1" class="servo"/>
    <position name="s_2" joint="s_2" class="servo"/>
    <position name="s_3" joint="s_3" class="servo"/>
  </actuator>
</mujoco>
