<!-- The robot on flat ground (z = 0), with lights and the off-screen buffer the renderer needs. -->
<mujoco model="cyberdog2 scene">
  <include file="cyberdog2.xml"/>
  <statistic center="0 0 0.2" extent="1.0"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <quality offsamples="0" shadowsize="1024"/>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.36 0.40" rgb2="0.24 0.27 0.30" width="512" height="512" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.05"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.8" rgb2="0.1 0.12 0.16" width="256" height="256"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0.3 -1" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" conaffinity="2" friction="0.7 0.005 0.0001"/>
  </worldbody>
</mujoco>
