<!-- A pick-and-place cell in the seed workspace (mjcf/tasks/pick_place.json): the lab workspace of
     seed_workspace.xml (the UR5 at a 22.5 degree yaw, the frame's nine capsules) with two stands on
     the table, one each side of the post. On the left stand sits the part, a 40 x 40 x 60 mm block
     (its own body, "part"), in a nest that holds it 4 mm above the stand's top; the right stand is
     the fixture it is carried to, around the post. The tool (tool_col on body tool0) grips the part
     at its top face: the task's approach ends with the tool's capsule 0.1 mm above it (the TCP,
     tcp, is the capsule's end point; its rounded end reaches 30 mm beyond). -->
<mujoco model="pick_place">
  <include file="../ur5/ur5_common.xml"/>

  <default>
    <default class="stand">
      <geom type="box" contype="1" conaffinity="1" rgba="0.45 0.5 0.55 1"/>
    </default>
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
    <geom name="obs_post" class="obstacle" fromto="0.45 0 0.0 0.45 0 0.46" size="0.07"/>

    <!-- the stands: 120 x 120 mm, top at z = 0.10 -->
    <geom name="pick_stand" class="stand" pos="0.35 -0.40 -0.05" size="0.06 0.06 0.15"/>
    <geom name="place_stand" class="stand" pos="0.35 0.40 -0.05" size="0.06 0.06 0.15"/>
    <!-- the part: bottom 4 mm above the pick stand, top face (the grasp) at z = 0.164 -->
    <body name="part" pos="0.35 -0.40 0.134">
      <geom name="part_block" type="box" size="0.02 0.02 0.03" contype="1" conaffinity="1"
            rgba="0.95 0.75 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
