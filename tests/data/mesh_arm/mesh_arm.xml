<!-- A UR5-like arm of our own whose collision geoms are all meshes: convex hulls given inline
     (octagonal prisms for the housings and tubes, boxes with every corner cut for the base and the
     tool), so that planning is exercised on GJK distances rather than on capsules. The chain is
     the UR5's DH table (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465,
     d6 = 0.0823 m), as in mjcf/ur5/ur5_arm.xml: body k turns about its local z axis and q = 0 is
     the DH zero configuration. Each hull lies inside the capsule of the same link in ur5_arm.xml
     (its vertices on the capsule's circle, its ends within the capsule's caps), so the self-contact
     exclusions of ur5_common.xml carry over. Vertices are in the body frames. Angles in radians. -->
<mujoco model="mesh_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicit"/>

  <default>
    <default class="mesh_arm">
      <joint axis="0 0 1" range="-6.283185307179586 6.283185307179586" armature="0.1" damping="1"/>
      <geom type="mesh" contype="1" conaffinity="1" group="0" rgba="0.72 0.74 0.78 1"/>
      <site size="0.005" rgba="1 0.5 0 1" group="4"/>
      <general gaintype="fixed" biastype="affine" gainprm="2000" biasprm="0 -2000 -200"
               ctrlrange="-6.283185307179586 6.283185307179586" forcerange="-150 150"/>
      <default class="mesh_arm_elbow">
        <joint range="-3.141592653589793 3.141592653589793"/>
        <general ctrlrange="-3.141592653589793 3.141592653589793"/>
      </default>
      <default class="mesh_arm_wrist">
        <general gainprm="500" biasprm="0 -500 -50" forcerange="-28 28"/>
      </default>
      <default class="mesh_arm_housing">
        <geom rgba="0.35 0.55 0.75 1"/>
      </default>
    </default>
  </default>

  <asset>
    <mesh name="base_hull"
          vertex="-0.058 -0.068 0  -0.068 -0.058 0  -0.068 -0.068 0.01  -0.058 -0.068 0.03  -0.068 -0.058 0.03  -0.068 -0.068 0.02  -0.058 0.068 0  -0.068 0.058 0  -0.068 0.068 0.01  -0.058 0.068 0.03  -0.068 0.058 0.03  -0.068 0.068 0.02  0.058 -0.068 0  0.068 -0.058 0  0.068 -0.068 0.01  0.058 -0.068 0.03  0.068 -0.058 0.03  0.068 -0.068 0.02  0.058 0.068 0  0.068 0.058 0  0.068 0.068 0.01  0.058 0.068 0.03  0.068 0.058 0.03  0.068 0.068 0.02"/>
    <mesh name="shoulder_hull"
          vertex="0.0554 0.055 0.1121  0.023 0.055 0.1446  -0.023 0.055 0.1446  -0.0554 0.055 0.1121  -0.0554 0.055 0.0662  -0.023 0.055 0.0337  0.023 0.055 0.0337  0.0554 0.055 0.0662  0.0554 -0.125 0.1121  0.023 -0.125 0.1446  -0.023 -0.125 0.1446  -0.0554 -0.125 0.1121  -0.0554 -0.125 0.0662  -0.023 -0.125 0.0337  0.023 -0.125 0.0337  0.0554 -0.125 0.0662"/>
    <mesh name="upper_arm_hull"
          vertex="0.03 0.0499 0.1565  0.03 0.0207 0.1857  0.03 -0.0207 0.1857  0.03 -0.0499 0.1565  0.03 -0.0499 0.1152  0.03 -0.0207 0.086  0.03 0.0207 0.086  0.03 0.0499 0.1152  -0.455 0.0499 0.1565  -0.455 0.0207 0.1857  -0.455 -0.0207 0.1857  -0.455 -0.0499 0.1565  -0.455 -0.0499 0.1152  -0.455 -0.0207 0.086  -0.455 0.0207 0.086  -0.455 0.0499 0.1152"/>
    <mesh name="elbow_hull"
          vertex="0.0462 0.0191 -0.005  0.0191 0.0462 -0.005  -0.0191 0.0462 -0.005  -0.0462 0.0191 -0.005  -0.0462 -0.0191 -0.005  -0.0191 -0.0462 -0.005  0.0191 -0.0462 -0.005  0.0462 -0.0191 -0.005  0.0462 0.0191 0.12  0.0191 0.0462 0.12  -0.0191 0.0462 0.12  -0.0462 0.0191 0.12  -0.0462 -0.0191 0.12  -0.0191 -0.0462 0.12  0.0191 -0.0462 0.12  0.0462 -0.0191 0.12"/>
    <mesh name="forearm_hull"
          vertex="0.025 0.0416 0.0334  0.025 0.0172 0.0577  0.025 -0.0172 0.0577  0.025 -0.0416 0.0334  0.025 -0.0416 -0.0011  0.025 -0.0172 -0.0254  0.025 0.0172 -0.0254  0.025 0.0416 -0.0011  -0.415 0.0416 0.0334  -0.415 0.0172 0.0577  -0.415 -0.0172 0.0577  -0.415 -0.0416 0.0334  -0.415 -0.0416 -0.0011  -0.415 -0.0172 -0.0254  -0.415 0.0172 -0.0254  -0.415 0.0416 -0.0011"/>
    <mesh name="wrist_1_hull"
          vertex="0.0388 0.0161 0.015  0.0161 0.0388 0.015  -0.0161 0.0388 0.015  -0.0388 0.0161 0.015  -0.0388 -0.0161 0.015  -0.0161 -0.0388 0.015  0.0161 -0.0388 0.015  0.0388 -0.0161 0.015  0.0388 0.0161 0.129  0.0161 0.0388 0.129  -0.0161 0.0388 0.129  -0.0388 0.0161 0.129  -0.0388 -0.0161 0.129  -0.0161 -0.0388 0.129  0.0161 -0.0388 0.129  0.0388 -0.0161 0.129"/>
    <mesh name="wrist_2_hull"
          vertex="0.0388 0.0161 -0.02  0.0161 0.0388 -0.02  -0.0161 0.0388 -0.02  -0.0388 0.0161 -0.02  -0.0388 -0.0161 -0.02  -0.0161 -0.0388 -0.02  0.0161 -0.0388 -0.02  0.0388 -0.0161 -0.02  0.0388 0.0161 0.07  0.0161 0.0388 0.07  -0.0161 0.0388 0.07  -0.0388 0.0161 0.07  -0.0388 -0.0161 0.07  -0.0161 -0.0388 0.07  0.0161 -0.0388 0.07  0.0388 -0.0161 0.07"/>
    <mesh name="wrist_3_hull"
          vertex="0.0388 0.0161 -0.02  0.0161 0.0388 -0.02  -0.0161 0.0388 -0.02  -0.0388 0.0161 -0.02  -0.0388 -0.0161 -0.02  -0.0161 -0.0388 -0.02  0.0161 -0.0388 -0.02  0.0388 -0.0161 -0.02  0.0388 0.0161 0.075  0.0161 0.0388 0.075  -0.0161 0.0388 0.075  -0.0388 0.0161 0.075  -0.0388 -0.0161 0.075  -0.0161 -0.0388 0.075  0.0161 -0.0388 0.075  0.0388 -0.0161 0.075"/>
    <mesh name="tool_hull"
          vertex="-0.015 -0.021 0  -0.021 -0.015 0  -0.021 -0.021 0.006  -0.015 -0.021 0.15  -0.021 -0.015 0.15  -0.021 -0.021 0.144  -0.015 0.021 0  -0.021 0.015 0  -0.021 0.021 0.006  -0.015 0.021 0.15  -0.021 0.015 0.15  -0.021 0.021 0.144  0.015 -0.021 0  0.021 -0.015 0  0.021 -0.021 0.006  0.015 -0.021 0.15  0.021 -0.015 0.15  0.021 -0.021 0.144  0.015 0.021 0  0.021 0.015 0  0.021 0.021 0.006  0.015 0.021 0.15  0.021 0.015 0.15  0.021 0.021 0.144"/>
  </asset>

  <worldbody>
    <body name="base_link" childclass="mesh_arm">
      <inertial mass="2.6" pos="0 0 0.03" diaginertia="0.006 0.006 0.0072"/>
      <geom name="base_col" mesh="base_hull" class="mesh_arm_housing"/>
      <body name="shoulder_link">
        <inertial mass="3.7" pos="0 0 0.089159" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan_joint"/>
        <geom name="shoulder_col" mesh="shoulder_hull" class="mesh_arm_housing"/>
        <body name="upper_arm_link" pos="0 0 0.089159" quat="0.7071067811865476 0.7071067811865476 0 0">
          <inertial mass="7.199" pos="-0.2125 0 0.13585" diaginertia="0.0151074 0.133886 0.133886"/>
          <joint name="shoulder_lift_joint"/>
          <geom name="upper_arm_col" mesh="upper_arm_hull"/>
          <body name="forearm_link" pos="-0.425 0 0">
            <inertial mass="2.275" pos="-0.19613 0 0.01615" diaginertia="0.004095 0.0311796 0.0311796"/>
            <joint name="elbow_joint" class="mesh_arm_elbow"/>
            <geom name="elbow_col" mesh="elbow_hull" class="mesh_arm_housing"/>
            <geom name="forearm_col" mesh="forearm_hull"/>
            <body name="wrist_1_link" pos="-0.39225 0 0">
              <inertial mass="1.219" pos="0 0 0.10915" diaginertia="0.0021942 0.0021942 0.0025599"/>
              <joint name="wrist_1_joint" class="mesh_arm_wrist"/>
              <geom name="wrist_1_col" mesh="wrist_1_hull" class="mesh_arm_housing"/>
              <body name="wrist_2_link" pos="0 0 0.10915" quat="0.7071067811865476 0.7071067811865476 0 0">
                <inertial mass="1.219" pos="0 0 0.09465" diaginertia="0.0021942 0.0021942 0.0025599"/>
                <joint name="wrist_2_joint" class="mesh_arm_wrist"/>
                <geom name="wrist_2_col" mesh="wrist_2_hull" class="mesh_arm_housing"/>
                <body name="wrist_3_link" pos="0 0 0.09465" quat="0.7071067811865476 -0.7071067811865476 0 0">
                  <inertial mass="0.1879" pos="0 0 0.1" diaginertia="0.0003 0.0003 0.0001"/>
                  <joint name="wrist_3_joint" class="mesh_arm_wrist"/>
                  <geom name="wrist_3_col" mesh="wrist_3_hull" class="mesh_arm_housing"/>
                  <!-- the flange (DH frame 6) and a 0.15 m tool along its z axis -->
                  <body name="tool0" pos="0 0 0.0823">
                    <inertial mass="0.2" pos="0 0 0.075" diaginertia="0.0004 0.0004 0.0001"/>
                    <geom name="tool_col" mesh="tool_hull" rgba="0.3 0.3 0.3 1"/>
                    <site name="flange" pos="0 0 0"/>
                    <site name="tcp" pos="0 0 0.15"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- The base is welded to the world, so MuJoCo's parent/child filter does not apply to it. -->
    <exclude body1="base_link" body2="shoulder_link"/>
    <!-- As on the UR5: housings that meet only at a joint axis, at a distance no joint angle
         changes (the wrists turn endlessly). The tool is a body of its own and stays checked. -->
    <exclude body1="forearm_link" body2="wrist_2_link"/>
    <exclude body1="wrist_1_link" body2="wrist_3_link"/>
  </contact>

  <actuator>
    <general class="mesh_arm" name="shoulder_pan" joint="shoulder_pan_joint"/>
    <general class="mesh_arm" name="shoulder_lift" joint="shoulder_lift_joint"/>
    <general class="mesh_arm_elbow" name="elbow" joint="elbow_joint"/>
    <general class="mesh_arm_wrist" name="wrist_1" joint="wrist_1_joint"/>
    <general class="mesh_arm_wrist" name="wrist_2" joint="wrist_2_joint"/>
    <general class="mesh_arm_wrist" name="wrist_3" joint="wrist_3_joint"/>
  </actuator>
</mujoco>
