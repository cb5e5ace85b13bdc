<!-- A shelf with an open front facing the robot: the goal is inside it, reached through a
     window 0.45 m wide and 0.3 m high. 17 capsules with the table. -->
<mujoco model="shelf">
  <include file="../ur5/ur5_common.xml"/>
  <default>
    <default class="obstacle">
      <geom type="capsule" contype="1" conaffinity="1" rgba="0.8 0.35 0.3 0.9"/>
    </default>
  </default>
  <visual>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="overview" mode="targetbody" target="ur5_mount" pos="2.2 -1.9 1.6"/>
    <body name="ur5_mount">
      <include file="../ur5/ur5_arm.xml"/>
    </body>
    <geom name="obs_table" class="obstacle" fromto="-0.6 0 -0.49 0.6 0 -0.49" size="0.5" rgba="0.6 0.5 0.4 1"/>
    <geom name="obs_shelf_bottom0" class="obstacle" fromto="0.500 -0.200 0.250 0.800 -0.200 0.250" size="0.025"/>
    <geom name="obs_shelf_top0" class="obstacle" fromto="0.500 -0.200 0.600 0.800 -0.200 0.600" size="0.025"/>
    <geom name="obs_shelf_bottom1" class="obstacle" fromto="0.500 0.000 0.250 0.800 0.000 0.250" size="0.025"/>
    <geom name="obs_shelf_top1" class="obstacle" fromto="0.500 0.000 0.600 0.800 0.000 0.600" size="0.025"/>
    <geom name="obs_shelf_bottom2" class="obstacle" fromto="0.500 0.200 0.250 0.800 0.200 0.250" size="0.025"/>
    <geom name="obs_shelf_top2" class="obstacle" fromto="0.500 0.200 0.600 0.800 0.200 0.600" size="0.025"/>
    <geom name="obs_shelf_left0" class="obstacle" fromto="0.500 0.250 0.250 0.500 0.250 0.600" size="0.025"/>
    <geom name="obs_shelf_left1" class="obstacle" fromto="0.650 0.250 0.250 0.650 0.250 0.600" size="0.025"/>
    <geom name="obs_shelf_left2" class="obstacle" fromto="0.800 0.250 0.250 0.800 0.250 0.600" size="0.025"/>
    <geom name="obs_shelf_right0" class="obstacle" fromto="0.500 -0.250 0.250 0.500 -0.250 0.600" size="0.025"/>
    <geom name="obs_shelf_right1" class="obstacle" fromto="0.650 -0.250 0.250 0.650 -0.250 0.600" size="0.025"/>
    <geom name="obs_shelf_right2" class="obstacle" fromto="0.800 -0.250 0.250 0.800 -0.250 0.600" size="0.025"/>
    <geom name="obs_shelf_back0" class="obstacle" fromto="0.800 -0.100 0.250 0.800 -0.100 0.600" size="0.025"/>
    <geom name="obs_shelf_back1" class="obstacle" fromto="0.800 0.100 0.250 0.800 0.100 0.600" size="0.025"/>
    <geom name="obs_shelf_front_bottom" class="obstacle" fromto="0.500 -0.250 0.250 0.500 0.250 0.250" size="0.025"/>
    <geom name="obs_shelf_front_top" class="obstacle" fromto="0.500 -0.250 0.600 0.500 0.250 0.600" size="0.025"/>
  </worldbody>
</mujoco>
