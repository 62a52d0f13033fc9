<mujoco model="ra605 scene">
  <include file="ra605.xml"/>

  <statistic center="0.3 0.2 0.4" extent="1.0"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <global azimuth="135" elevation="-25"/>
    <quality shadowsize="4096"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
      markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
  </asset>

  <worldbody>
    <light pos="0 0 1.8" dir="0 0 -1" directional="true"/>
    <light pos="1.0 -1.0 2.0" dir="-0.4 0.4 -1" diffuse="0.4 0.4 0.4"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane"/>
  </worldbody>

  <keyframe>
    <!-- tool-down pose with the TCP at (0.34, 0.45, 0.25), 0.10 m above the start A of the
         paper's line; computed by reach.py (closed-form IK, q5 = 90 deg - q2 - q3) -->
    <key name="home" qpos="0.923749 0.682678 -0.213028 0 1.1011463268 0"/>
  </keyframe>
</mujoco>
