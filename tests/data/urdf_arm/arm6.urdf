<?xml version="1.0"?>
<!-- A six-joint test arm for urplan's URDF route, written for the tests (no meshes): UR5-like
     dimensions in the UR5 DH frames (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915,
     d5 = 0.09465, d6 = 0.0823 m), so q = 0 is the DH zero pose. Collision shapes are cylinders and
     boxes. The 'world' link carries the arm and the obstacles by fixed joints; MuJoCo 2.2 compiles
     the obstacles into bodies welded to the world.
     The <mujoco> element is MuJoCo's URDF extension: fusestatic="false" keeps base_link (and
     tool0) as bodies of their own, so that urplan sees the base as the body that carries the
     shoulder and does not pair the two (they overlap at the shoulder joint, as on a real UR). -->
<robot name="arm6">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" strippath="true"/>
  </mujoco>

  <link name="world"/>

  <!-- the arm -->
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="2.6"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.0072"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.015"/>
      <geometry><cylinder radius="0.075" length="0.03"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0.089159"/>
      <mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
    <!-- the shoulder-lift motor, along the lift axis (-y), at height d1 -->
    <collision>
      <origin xyz="0 -0.035 0.089159" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.13585"/>
      <mass value="7.199"/>
      <inertia ixx="0.0151074" ixy="0" ixz="0" iyy="0.133886" iyz="0" izz="0.133886"/>
    </inertial>
    <!-- the tube, 0.425 m along -x, offset 0.13585 m along the lift axis -->
    <collision>
      <origin xyz="-0.2125 0 0.13585" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
    </collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.19613 0 0.01615"/>
      <mass value="2.275"/>
      <inertia ixx="0.004095" ixy="0" ixz="0" iyy="0.0311796" iyz="0" izz="0.0311796"/>
    </inertial>
    <!-- the elbow housing, from the tube up to the upper arm's tube -->
    <collision>
      <origin xyz="0 0 0.058075"/>
      <geometry><cylinder radius="0.05" length="0.08385"/></geometry>
    </collision>
    <!-- the tube, 0.39225 m along -x -->
    <collision>
      <origin xyz="-0.196125 0 0.01615" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.39225"/></geometry>
    </collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0 0.10915"/>
      <mass value="1.219"/>
      <inertia ixx="0.0021942" ixy="0" ixz="0" iyy="0.0021942" iyz="0" izz="0.0025599"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.072075"/>
      <geometry><cylinder radius="0.042" length="0.07415"/></geometry>
    </collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0.09465"/>
      <mass value="1.219"/>
      <inertia ixx="0.0021942" ixy="0" ixz="0" iyy="0.0021942" iyz="0" izz="0.0025599"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><cylinder radius="0.042" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="0.4"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0002"/>
    </inertial>
    <!-- the wrist up to the flange at d6 = 0.0823 m -->
    <collision>
      <origin xyz="0 0 0.04115"/>
      <geometry><cylinder radius="0.042" length="0.0823"/></geometry>
    </collision>
    <!-- a boxy tool on the flange, 0.1 m long -->
    <collision>
      <origin xyz="0 0 0.1323"/>
      <geometry><box size="0.06 0.04 0.1"/></geometry>
    </collision>
  </link>

  <!-- the flange frame, as UR's own URDF names it (a body of its own with fusestatic="false") -->
  <joint name="wrist_3_to_tool0" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

  <!-- obstacles: collision shapes on links fixed to the world -->
  <joint name="world_to_table" type="fixed">
    <parent link="world"/>
    <child link="table"/>
    <origin xyz="0 0 -0.02"/>
  </joint>
  <link name="table">
    <collision><geometry><box size="1.6 1.6 0.04"/></geometry></collision>
  </link>

  <joint name="world_to_post" type="fixed">
    <parent link="world"/>
    <child link="post"/>
    <origin xyz="0.5 0 0.4"/>
  </joint>
  <link name="post">
    <collision><geometry><cylinder radius="0.05" length="0.8"/></geometry></collision>
  </link>

  <joint name="world_to_shelf" type="fixed">
    <parent link="world"/>
    <child link="shelf"/>
    <origin xyz="-0.1 0.55 0.45"/>
  </joint>
  <link name="shelf">
    <collision><geometry><box size="0.6 0.3 0.02"/></geometry></collision>
  </link>

  <joint name="world_to_beam" type="fixed">
    <parent link="world"/>
    <child link="beam"/>
    <origin xyz="-0.45 -0.2 0.9" rpy="0 0 0.6"/>
  </joint>
  <link name="beam">
    <collision><geometry><box size="0.08 1.0 0.08"/></geometry></collision>
  </link>
</robot>
