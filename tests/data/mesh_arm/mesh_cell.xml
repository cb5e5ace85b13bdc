<!-- A cell for the mesh arm (mesh_arm.xml, its base at the origin on the table top, z = 0) with an
     obstacle of every convex type but the capsule: boxes (the table, an upright block, a rotated
     wall), cylinders (a vertical post, a horizontal bar across the front), an ellipsoid and a mesh
     post (a hexagonal prism given inline). They stand within the arm's reach on every side, so
     that motions between the problems' poses have to go around them (mesh_cell_*.json). -->
<mujoco model="mesh_cell">
  <include file="mesh_arm.xml"/>

  <default>
    <default class="obstacle">
      <geom contype="1" conaffinity="1" rgba="0.8 0.35 0.3 0.9"/>
    </default>
  </default>

  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <mesh name="post_hull"
          vertex="0.052 0.03 0  0 0.06 0  -0.052 0.03 0  -0.052 -0.03 0  0 -0.06 0  0.052 -0.03 0  0.052 0.03 0.55  0 0.06 0.55  -0.052 0.03 0.55  -0.052 -0.03 0.55  0 -0.06 0.55  0.052 -0.03 0.55"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.7 0.85" rgb2="0.15 0.17 0.22"
             width="256" height="256"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="overview" mode="targetbody" target="base_link" pos="1.6 -1.6 1.4"/>
    <!-- For pictures only: a floor below the table (contype 0: never collides). -->
    <geom name="floor" type="plane" pos="0 0 -0.8" size="3 3 0.1" rgba="0.3 0.32 0.35 1"
          contype="0" conaffinity="0"/>

    <geom name="obs_table" class="obstacle" type="box" pos="0.05 0 -0.04" size="0.85 0.75 0.04"
          rgba="0.6 0.5 0.4 1"/>
    <geom name="obs_block" class="obstacle" type="box" pos="0.45 -0.3 0.12" size="0.1 0.1 0.12"/>
    <!-- a wall turned 30 degrees (0.5235987755982988 rad) about z -->
    <geom name="obs_wall" class="obstacle" type="box" pos="-0.15 0.55 0.3" size="0.25 0.025 0.3"
          euler="0 0 0.5235987755982988"/>
    <geom name="obs_post" class="obstacle" type="cylinder" pos="0.5 0.2 0.25" size="0.05 0.25"/>
    <geom name="obs_bar" class="obstacle" type="cylinder" fromto="0.3 -0.6 0.65 0.3 0.6 0.65"
          size="0.03"/>
    <geom name="obs_ellipsoid" class="obstacle" type="ellipsoid" pos="-0.45 -0.35 0.3"
          size="0.1 0.14 0.2"/>
    <geom name="obs_hull" class="obstacle" type="mesh" mesh="post_hull" pos="-0.45 0.15 0"/>
  </worldbody>
</mujoco>
