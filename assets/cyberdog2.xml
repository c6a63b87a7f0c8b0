<!-- CyberDog2-class quadruped, primitive geoms only, with the robot's link dimensions, masses and
     inertias (rotors merged into the links that carry them). URDF sign convention: standing hip > 0,
     knee < 0 (docs/formats.md). Torque motors only: PD, torque clamp and torque-speed curve are in
     engine/robot/actuator.cpp. Total mass 4.03 + 4 x (0.4107 + 0.5954 + 0.116) = 8.518 kg. -->
<mujoco model="cyberdog2">
  <compiler angle="radian" autolimits="true"/>
  <!-- Elliptic friction cones: Coulomb friction alike in every direction. MuJoCo's default pyramid
       is inscribed in the cone along the floor's x and y axes (0.71 mu on the diagonals), which
       makes a flip's push depend on the robot's heading in the world. -->
  <option timestep="0.001" cone="elliptic"/>
  <default>
    <default class="robot">
      <joint damping="0.01" frictionloss="0.1" armature="0.00287"/>
      <!-- robot geoms touch the floor (contype 1 / conaffinity 2) but never each other -->
      <geom contype="2" conaffinity="1" friction="0.2 0.005 0.0001" rgba="0.25 0.27 0.3 1"/>
      <motor ctrllimited="false"/>
      <default class="foot">
        <geom type="sphere" size="0.019" friction="0.3 0.005 0.0001" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="trunk" pos="0 0 0.3" childclass="robot">
      <freejoint name="root"/>
      <inertial pos="0.0273 -0.000242 0.0143" mass="4.03" fullinertia="0.0185 0.0517 0.0483 -0.000173 -0.0102 -0.0000283"/>
      <geom name="trunk" type="box" size="0.118 0.095 0.0545" rgba="0.85 0.86 0.88 1"/>
      <geom name="head1" type="box" pos="0.256 0 0.120" size="0.038 0.030 0.020" rgba="0.2 0.2 0.22 1"/>
      <geom name="head2" type="box" pos="0.225 0 0.150" size="0.010 0.040 0.050" rgba="0.2 0.2 0.22 1"/>
      <!-- The neck, joining the head to the trunk: visual only (contype and conaffinity 0: no
           contacts; the trunk's <inertial> gives the body's mass, so no geom of it adds any). -->
      <geom name="neck" type="box" pos="0.1625 0 0.0825" euler="0 -0.597 0" size="0.08 0.035 0.025" contype="0" conaffinity="0" rgba="0.2 0.2 0.22 1"/>
      <site name="imu" pos="0.0334 -0.0172765 0.0510469" size="0.01" rgba="1 0.4 0 1"/>
      <body name="FR_abad" pos="0.164 -0.042 0">
        <inertial pos="-0.00392 -0.0150 -0.000306" mass="0.4107" diaginertia="0.00019 0.000276 0.000233"/>
        <joint name="FR_abad" axis="1 0 0" range="-0.6807 0.6807"/>
        <geom name="FR_abad" type="cylinder" size="0.039 0.0175" zaxis="0 1 0"/>
        <body name="FR_thigh" pos="0 -0.094 0">
          <inertial pos="-0.00212 0.0212 -0.0184" mass="0.5954" diaginertia="0.00101 0.000983 0.000347"/>
          <joint name="FR_hip" axis="0 1 0" range="-1.3265 2.7925"/>
          <geom name="FR_thigh" type="box" pos="0 0 -0.06" size="0.0125 0.017 0.06"/>
          <body name="FR_calf" pos="0 0 -0.12">
            <inertial pos="0.0006 -0.0000472 -0.0893" mass="0.116" diaginertia="0.000668 0.000674 0.0000154"/>
            <joint name="FR_knee" axis="0 1 0" range="-2.5307 -0.5236"/>
            <geom name="FR_calf" type="box" pos="0 0 -0.091705" size="0.008 0.008 0.0917"/>
            <geom name="FR_knee_bump" type="sphere" pos="-0.01 0 -0.007" size="0.016"/>
            <geom name="FR_foot" class="foot" pos="0.0055 0 -0.17391"/>
            <site name="FR_foot" pos="0.0055 0 -0.17391" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="FL_abad" pos="0.164 0.042 0">
        <inertial pos="-0.00392 0.0150 -0.000306" mass="0.4107" diaginertia="0.00019 0.000276 0.000233"/>
        <joint name="FL_abad" axis="1 0 0" range="-0.6807 0.6807"/>
        <geom name="FL_abad" type="cylinder" size="0.039 0.0175" zaxis="0 1 0"/>
        <body name="FL_thigh" pos="0 0.094 0">
          <inertial pos="-0.00212 -0.0212 -0.0184" mass="0.5954" diaginertia="0.00101 0.000983 0.000347"/>
          <joint name="FL_hip" axis="0 1 0" range="-1.3265 2.7925"/>
          <geom name="FL_thigh" type="box" pos="0 0 -0.06" size="0.0125 0.017 0.06"/>
          <body name="FL_calf" pos="0 0 -0.12">
            <inertial pos="0.0006 -0.0000472 -0.0893" mass="0.116" diaginertia="0.000668 0.000674 0.0000154"/>
            <joint name="FL_knee" axis="0 1 0" range="-2.5307 -0.5236"/>
            <geom name="FL_calf" type="box" pos="0 0 -0.091705" size="0.008 0.008 0.0917"/>
            <geom name="FL_knee_bump" type="sphere" pos="-0.01 0 -0.007" size="0.016"/>
            <geom name="FL_foot" class="foot" pos="0.0055 0 -0.17391"/>
            <site name="FL_foot" pos="0.0055 0 -0.17391" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="RR_abad" pos="-0.164 -0.042 0">
        <inertial pos="0.00392 -0.0150 -0.000306" mass="0.4107" diaginertia="0.00019 0.000276 0.000233"/>
        <joint name="RR_abad" axis="1 0 0" range="-0.6807 0.6807"/>
        <geom name="RR_abad" type="cylinder" size="0.039 0.0175" zaxis="0 1 0"/>
        <body name="RR_thigh" pos="0 -0.094 0">
          <inertial pos="-0.00212 0.0212 -0.0184" mass="0.5954" diaginertia="0.00101 0.000983 0.000347"/>
          <joint name="RR_hip" axis="0 1 0" range="-0.9774 3.1416"/>
          <geom name="RR_thigh" type="box" pos="0 0 -0.06" size="0.0125 0.017 0.06"/>
          <body name="RR_calf" pos="0 0 -0.12">
            <inertial pos="0.0006 -0.0000472 -0.0893" mass="0.116" diaginertia="0.000668 0.000674 0.0000154"/>
            <joint name="RR_knee" axis="0 1 0" range="-2.5307 -0.5236"/>
            <geom name="RR_calf" type="box" pos="0 0 -0.091705" size="0.008 0.008 0.0917"/>
            <geom name="RR_knee_bump" type="sphere" pos="-0.01 0 -0.007" size="0.016"/>
            <geom name="RR_foot" class="foot" pos="0.0055 0 -0.17391"/>
            <site name="RR_foot" pos="0.0055 0 -0.17391" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="RL_abad" pos="-0.164 0.042 0">
        <inertial pos="0.00392 0.0150 -0.000306" mass="0.4107" diaginertia="0.00019 0.000276 0.000233"/>
        <joint name="RL_abad" axis="1 0 0" range="-0.6807 0.6807"/>
        <geom name="RL_abad" type="cylinder" size="0.039 0.0175" zaxis="0 1 0"/>
        <body name="RL_thigh" pos="0 0.094 0">
          <inertial pos="-0.00212 -0.0212 -0.0184" mass="0.5954" diaginertia="0.00101 0.000983 0.000347"/>
          <joint name="RL_hip" axis="0 1 0" range="-0.9774 3.1416"/>
          <geom name="RL_thigh" type="box" pos="0 0 -0.06" size="0.0125 0.017 0.06"/>
          <body name="RL_calf" pos="0 0 -0.12">
            <inertial pos="0.0006 -0.0000472 -0.0893" mass="0.116" diaginertia="0.000668 0.000674 0.0000154"/>
            <joint name="RL_knee" axis="0 1 0" range="-2.5307 -0.5236"/>
            <geom name="RL_calf" type="box" pos="0 0 -0.091705" size="0.008 0.008 0.0917"/>
            <geom name="RL_knee_bump" type="sphere" pos="-0.01 0 -0.007" size="0.016"/>
            <geom name="RL_foot" class="foot" pos="0.0055 0 -0.17391"/>
            <site name="RL_foot" pos="0.0055 0 -0.17391" size="0.005"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="FR_abad" joint="FR_abad" class="robot"/>
    <motor name="FR_hip" joint="FR_hip" class="robot"/>
    <motor name="FR_knee" joint="FR_knee" class="robot"/>
    <motor name="FL_abad" joint="FL_abad" class="robot"/>
    <motor name="FL_hip" joint="FL_hip" class="robot"/>
    <motor name="FL_knee" joint="FL_knee" class="robot"/>
    <motor name="RR_abad" joint="RR_abad" class="robot"/>
    <motor name="RR_hip" joint="RR_hip" class="robot"/>
    <motor name="RR_knee" joint="RR_knee" class="robot"/>
    <motor name="RL_abad" joint="RL_abad" class="robot"/>
    <motor name="RL_hip" joint="RL_hip" class="robot"/>
    <motor name="RL_knee" joint="RL_knee" class="robot"/>
  </actuator>
  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
  </sensor>
</mujoco>
