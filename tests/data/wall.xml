<!-- A wall through the robot's workspace in the plane y = 0, from the table to above the arm's
     reach, with only a collar around the shoulder: the two halves are not connected. Used by the
     tests for a goal that no planner can reach. -->
<mujoco model="wall">
  <include file="../../mjcf/ur5/ur5_common.xml"/>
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
      <include file="../../mjcf/ur5/ur5_arm.xml"/>
    </body>
    <geom name="obs_table" class="obstacle" fromto="-0.6 0 -0.49 0.6 0 -0.49" size="0.5" rgba="0.6 0.5 0.4 1"/>
    <geom name="obs_wall_front0" class="obstacle" fromto="0.280 0.000 0.080 1.200 0.000 0.080" size="0.080"/>
    <geom name="obs_wall_back0" class="obstacle" fromto="-1.200 0.000 0.080 -0.280 0.000 0.080" size="0.080"/>
    <geom name="obs_wall_front1" class="obstacle" fromto="0.280 0.000 0.220 1.200 0.000 0.220" size="0.080"/>
    <geom name="obs_wall_back1" class="obstacle" fromto="-1.200 0.000 0.220 -0.280 0.000 0.220" size="0.080"/>
    <geom name="obs_wall_front2" class="obstacle" fromto="0.280 0.000 0.360 1.200 0.000 0.360" size="0.080"/>
    <geom name="obs_wall_back2" class="obstacle" fromto="-1.200 0.000 0.360 -0.280 0.000 0.360" size="0.080"/>
    <geom name="obs_wall_front3" class="obstacle" fromto="0.280 0.000 0.500 1.200 0.000 0.500" size="0.080"/>
    <geom name="obs_wall_back3" class="obstacle" fromto="-1.200 0.000 0.500 -0.280 0.000 0.500" size="0.080"/>
    <geom name="obs_wall_front4" class="obstacle" fromto="0.280 0.000 0.640 1.200 0.000 0.640" size="0.080"/>
    <geom name="obs_wall_back4" class="obstacle" fromto="-1.200 0.000 0.640 -0.280 0.000 0.640" size="0.080"/>
    <geom name="obs_wall_front5" class="obstacle" fromto="0.280 0.000 0.780 1.200 0.000 0.780" size="0.080"/>
    <geom name="obs_wall_back5" class="obstacle" fromto="-1.200 0.000 0.780 -0.280 0.000 0.780" size="0.080"/>
    <geom name="obs_wall_front6" class="obstacle" fromto="0.280 0.000 0.920 1.200 0.000 0.920" size="0.080"/>
    <geom name="obs_wall_back6" class="obstacle" fromto="-1.200 0.000 0.920 -0.280 0.000 0.920" size="0.080"/>
    <geom name="obs_wall_front7" class="obstacle" fromto="0.280 0.000 1.060 1.200 0.000 1.060" size="0.080"/>
    <geom name="obs_wall_back7" class="obstacle" fromto="-1.200 0.000 1.060 -0.280 0.000 1.060" size="0.080"/>
    <geom name="obs_wall_front8" class="obstacle" fromto="0.280 0.000 1.200 1.200 0.000 1.200" size="0.080"/>
    <geom name="obs_wall_back8" class="obstacle" fromto="-1.200 0.000 1.200 -0.280 0.000 1.200" size="0.080"/>
    <geom name="obs_wall_front9" class="obstacle" fromto="0.280 0.000 1.340 1.200 0.000 1.340" size="0.080"/>
    <geom name="obs_wall_back9" class="obstacle" fromto="-1.200 0.000 1.340 -0.280 0.000 1.340" size="0.080"/>
    <geom name="obs_wall_top0" class="obstacle" fromto="-0.280 0.000 0.360 0.280 0.000 0.360" size="0.080"/>
    <geom name="obs_wall_top1" class="obstacle" fromto="-0.280 0.000 0.500 0.280 0.000 0.500" size="0.080"/>
    <geom name="obs_wall_top2" class="obstacle" fromto="-0.280 0.000 0.640 0.280 0.000 0.640" size="0.080"/>
    <geom name="obs_wall_top3" class="obstacle" fromto="-0.280 0.000 0.780 0.280 0.000 0.780" size="0.080"/>
    <geom name="obs_wall_top4" class="obstacle" fromto="-0.280 0.000 0.920 0.280 0.000 0.920" size="0.080"/>
    <geom name="obs_wall_top5" class="obstacle" fromto="-0.280 0.000 1.060 0.280 0.000 1.060" size="0.080"/>
    <geom name="obs_wall_top6" class="obstacle" fromto="-0.280 0.000 1.200 0.280 0.000 1.200" size="0.080"/>
    <geom name="obs_wall_top7" class="obstacle" fromto="-0.280 0.000 1.340 0.280 0.000 1.340" size="0.080"/>
  </worldbody>
</mujoco>
