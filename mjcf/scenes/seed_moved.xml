<!-- A variant of seed_workspace.xml with the obstacle (obs_post) moved to x 0.35, y 0.25 (urplan scene move).
     The lab workspace of the report that started urplan: a UR5 on a table, mounted at a 22.5 degree yaw,
     inside a frame of four pillars joined by top bars, with one obstacle in the middle of the way.
     Nine capsules [x1 y1 z1 x2 y2 z2 r] in metres (world frame, z up, table top at z = 0).
     Every radius is the measured one plus a safety inflation of 0.02 m. -->
<mujoco model="seed_workspace">
  <include file="../ur5/ur5_common.xml"/>

  <default>
    <default class="obstacle">
      <geom type="capsule" contype="1" conaffinity="1" rgba="0.8 0.35 0.3 0.9"/>
    </default>
  </default>

  <visual>
    <global offwidth="1920" offheight="1080"/>
  </visual>

  <!-- For pictures only: a sky and a floor below the table (contype 0: never collides). -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.7 0.85" rgb2="0.15 0.17 0.22"
             width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.34 0.37" rgb2="0.27 0.29 0.32"
             width="512" height="512" mark="edge" markrgb="0.42 0.44 0.47"/>
    <material name="floor" texture="grid" texrepeat="6 6" reflectance="0.05"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="overview" mode="targetbody" target="ur5_mount" pos="0.25 -1.95 1.55"/>
    <geom name="floor" type="plane" pos="0 0 -1" size="3 3 0.1" material="floor" contype="0"
          conaffinity="0"/>

    <!-- yaw 22.5 deg = 0.39269908169872414 rad about z -->
    <body name="ur5_mount" euler="0 0 0.39269908169872414">
      <include file="../ur5/ur5_arm.xml"/>
    </body>

    <!-- the table top: a long capsule whose top line is the table surface (real radius 0.48) -->
    <geom name="obs_table" class="obstacle" fromto="-0.6 0 -0.49 0.6 0 -0.49" size="0.5" rgba="0.6 0.5 0.4 1"/>
    <!-- the four pillars of the frame (real radius 0.04) -->
    <geom name="obs_pillar_fl" class="obstacle" fromto="0.75 0.55 -0.2 0.75 0.55 1.1" size="0.06"/>
    <geom name="obs_pillar_fr" class="obstacle" fromto="0.75 -0.55 -0.2 0.75 -0.55 1.1" size="0.06"/>
    <geom name="obs_pillar_bl" class="obstacle" fromto="-0.75 0.55 -0.2 -0.75 0.55 1.1" size="0.06"/>
    <geom name="obs_pillar_br" class="obstacle" fromto="-0.75 -0.55 -0.2 -0.75 -0.55 1.1" size="0.06"/>
    <!-- the frame's top bars (real radius 0.03) -->
    <geom name="obs_bar_left" class="obstacle" fromto="-0.75 0.55 1.1 0.75 0.55 1.1" size="0.05"/>
    <geom name="obs_bar_right" class="obstacle" fromto="-0.75 -0.55 1.1 0.75 -0.55 1.1" size="0.05"/>
    <geom name="obs_bar_back" class="obstacle" fromto="-0.75 -0.55 1.1 -0.75 0.55 1.1" size="0.05"/>
    <!-- the obstacle in the middle of the way (real radius 0.05) -->
    <geom name="obs_post" class="obstacle" fromto="0.35 0.25 0 0.35 0.25 0.46" size="0.07"/>
  </worldbody>
</mujoco>
