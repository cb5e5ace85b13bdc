<!-- The UR5 alone, its base frame at the world origin (identity mount). -->
<mujoco model="ur5">
  <include file="ur5/ur5_common.xml"/>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <body name="ur5_mount">
      <include file="ur5/ur5_arm.xml"/>
    </body>
  </worldbody>
</mujoco>
