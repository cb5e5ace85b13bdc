<!-- UR5 (CB3): everything but the kinematic chain. Include this once at the top level of a scene,
     and ur5_arm.xml inside the body that mounts the robot. Angles are in radians. -->
<mujoco>
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicit"/>
  <!-- MuJoCo's default contact buffer (nconmax 100) serves dynamic playback; urplan's checker
       sizes its own. A larger njmax makes every mjData hundreds of MB in MuJoCo 2.2. -->

  <default>
    <default class="ur5">
      <joint axis="0 0 1" range="-6.283185307179586 6.283185307179586" armature="0.1" damping="1"/>
      <geom type="capsule" contype="1" conaffinity="1" group="0" rgba="0.72 0.74 0.78 1"/>
      <site size="0.005" rgba="1 0.5 0 1" group="4"/>
      <!-- Position servos: torque = kp (ctrl - q) - kv qdot, clipped to the UR5's joint torques. -->
      <general gaintype="fixed" biastype="affine" gainprm="2000" biasprm="0 -2000 -200"
               ctrlrange="-6.283185307179586 6.283185307179586" forcerange="-150 150"/>
      <default class="ur5_elbow">
        <joint range="-3.141592653589793 3.141592653589793"/>
        <general ctrlrange="-3.141592653589793 3.141592653589793"/>
      </default>
      <default class="ur5_wrist">
        <general gainprm="500" biasprm="0 -500 -50" forcerange="-28 28"/>
      </default>
      <default class="ur5_joint_housing">
        <geom rgba="0.35 0.55 0.75 1"/>
      </default>
      <default class="ur5_tool">
        <geom rgba="0.3 0.3 0.3 1"/>
      </default>
    </default>
  </default>

  <contact>
    <!-- The base is welded to the world, so MuJoCo's parent/child filter does not apply to it. -->
    <exclude body1="base_link" body2="shoulder_link"/>
    <!-- Housings that meet only at a joint axis, at a distance no joint angle changes (the UR5's
         wrists turn endlessly): the wrist 2 housing and the forearm tube (6 mm), the wrist 3
         housing and the wrist 1 housing (11 mm). The tool is a body of its own and stays checked. -->
    <exclude body1="forearm_link" body2="wrist_2_link"/>
    <exclude body1="wrist_1_link" body2="wrist_3_link"/>
  </contact>

  <actuator>
    <general class="ur5" name="shoulder_pan" joint="shoulder_pan_joint"/>
    <general class="ur5" name="shoulder_lift" joint="shoulder_lift_joint"/>
    <general class="ur5_elbow" name="elbow" joint="elbow_joint"/>
    <general class="ur5_wrist" name="wrist_1" joint="wrist_1_joint"/>
    <general class="ur5_wrist" name="wrist_2" joint="wrist_2_joint"/>
    <general class="ur5_wrist" name="wrist_3" joint="wrist_3_joint"/>
  </actuator>
</mujoco>
