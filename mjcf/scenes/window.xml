<!-- A wall of capsules 0.5 m in front of the robot with a window 0.3 m wide and 0.4 m high
     (y -0.15..0.15, z 0.30..0.70): the goal is reached through it. Written by urplan scene new. -->
<mujoco model="window">
  <include file="../ur5/ur5_common.xml"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="overview" mode="targetbody" target="robot_mount" pos="0.25 -1.95 1.55"/>
    <body name="robot_mount" pos="0 0 0" quat="1 0 0 0">
      <body name="ur5_mount">
        <include file="../ur5/ur5_arm.xml"/>
      </body>
    </body>
    <geom name="obs_table" type="capsule" fromto="-0.6 0 -0.49 0.6 0 -0.49" size="0.5" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_0" type="capsule" fromto="0.5 -0.6 0.05 0.5 0.6 0.05" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_1" type="capsule" fromto="0.5 -0.6 0.15 0.5 0.6 0.15" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_2" type="capsule" fromto="0.5 -0.6 0.25 0.5 0.6 0.25" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_3_right" type="capsule" fromto="0.5 -0.6 0.35 0.5 -0.2 0.35" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_3_left" type="capsule" fromto="0.5 0.2 0.35 0.5 0.6 0.35" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_4_right" type="capsule" fromto="0.5 -0.6 0.45 0.5 -0.2 0.45" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_4_left" type="capsule" fromto="0.5 0.2 0.45 0.5 0.6 0.45" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_5_right" type="capsule" fromto="0.5 -0.6 0.55 0.5 -0.2 0.55" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_5_left" type="capsule" fromto="0.5 0.2 0.55 0.5 0.6 0.55" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_6_right" type="capsule" fromto="0.5 -0.6 0.65 0.5 -0.2 0.65" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_6_left" type="capsule" fromto="0.5 0.2 0.65 0.5 0.6 0.65" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_7" type="capsule" fromto="0.5 -0.6 0.75 0.5 0.6 0.75" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
    <geom name="obs_wall_8" type="capsule" fromto="0.5 -0.6 0.85 0.5 0.6 0.85" size="0.05" rgba="0.8 0.35 0.3 0.9"/>
  </worldbody>
</mujoco>
