<!-- A six-joint arm without the UR structure, written for the tests of the numeric inverse
     kinematics: joint 3 is tilted 10 degrees against joint 2, and joint 6's axis passes 3 cm
     beside joint 5's (no wrist centre); joint 2 has a reference angle (ref: MuJoCo turns it by
     qpos - ref). Capsules and one box obstacle. -->
<mujoco model="offset_arm">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom type="capsule" size="0.04" rgba="0.7 0.7 0.75 1"/>
    <joint type="hinge" range="-3.14159 3.14159" damping="1"/>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.1" pos="0 0 -0.01" rgba="0.8 0.8 0.8 1"/>
    <geom name="block" type="box" size="0.1 0.1 0.2" pos="0.55 0.45 0.2" rgba="0.8 0.3 0.3 1"/>
    <body name="base" pos="0 0 0.05">
      <geom type="cylinder" size="0.07 0.05"/>
      <body name="link1">
        <joint name="j1" axis="0 0 1" range="-6.28319 6.28319"/>
        <geom fromto="0 0 0 0 0 0.3"/>
        <body name="link2" pos="0 0 0.3">
          <joint name="j2" axis="0 1 0" ref="0.3"/>
          <geom fromto="0 0 0 0.4 0 0"/>
          <body name="link3" pos="0.4 0 0">
            <joint name="j3" axis="0 0.9848077530122080 0.1736481776669303"/>
            <geom fromto="0 0 0 0.35 0 0" size="0.035"/>
            <body name="link4" pos="0.35 0 0">
              <joint name="j4" axis="1 0 0" range="-6.28319 6.28319"/>
              <geom fromto="0 0 0 0.08 0 0" size="0.03"/>
              <body name="link5" pos="0.08 0 0">
                <joint name="j5" axis="0 1 0"/>
                <geom fromto="0 0 0 0.06 0 0" size="0.03"/>
                <body name="link6" pos="0.06 0 0.03">
                  <joint name="j6" axis="1 0 0" range="-6.28319 6.28319"/>
                  <geom fromto="0 0 0 0.04 0 0" size="0.025"/>
                  <site name="tcp" pos="0.1 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- The base and the first link overlap at the first joint in every pose (MuJoCo collides
       them: the base is welded to the world, so its parent filter does not apply). -->
  <contact><exclude body1="base" body2="link1"/></contact>
</mujoco>
