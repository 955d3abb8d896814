<!-- Scene: the salamander robot on a flat floor. Loads on its own with mujoco.MjModel.from_xml_path.
     Timestep and solver here are the defaults; config/robot.yaml sets the ones training uses. -->
<mujoco model="salamander_scene">
  <include file="robot.xml"/>

  <!-- tolerance 1e-8 is MuJoCo's default: 1e-10 took ~20% more physics time (one more Newton
       iteration per step) for differences far below what the contacts' chaos adds in a second. -->
  <option timestep="0.005" integrator="implicitfast" cone="elliptic" solver="Newton"
          iterations="50" tolerance="1e-8"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="120" elevation="-25"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
  </asset>

  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="1" conaffinity="0"
          friction="1.0 0.005 0.0001" condim="3"/>
  </worldbody>
</mujoco>
