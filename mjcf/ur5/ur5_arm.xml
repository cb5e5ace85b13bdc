<!-- UR5 (CB3) kinematic chain, built from the published DH table:
       d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m,
       alpha = [pi/2, 0, 0, pi/2, -pi/2, 0].
     Body k carries joint k about its local z axis; its child sits at Trans_z(d_k) Trans_x(a_k) Rot_x(alpha_k),
     so every body frame is a DH frame and q = 0 is the DH zero configuration.
     The link offsets that DH folds into d4 (0.13585 to the upper arm, -0.1197 to the forearm) place the tubes.
     Capsules: radii of the real links. Include inside the body that mounts the robot. -->
<mujoco>
  <body name="base_link" childclass="ur5">
    <inertial mass="2.6" pos="0 0 0.03" diaginertia="0.006 0.006 0.0072"/>
    <geom name="base_col" class="ur5_joint_housing" fromto="0 0 0.0 0 0 0.03" size="0.075"/>
    <body name="shoulder_link">
      <inertial mass="3.7" pos="0 0 0.089159" diaginertia="0.0102675 0.0102675 0.00666"/>
      <joint name="shoulder_pan_joint"/>
      <!-- shoulder-lift motor: along the lift axis (-y here), centred at height d1 -->
      <geom name="shoulder_col" class="ur5_joint_housing" fromto="0 0.03 0.089159 0 -0.10 0.089159" size="0.06"/>
      <body name="upper_arm_link" pos="0 0 0.089159" quat="0.7071067811865476 0.7071067811865476 0 0">
        <inertial mass="7.199" pos="-0.2125 0 0.13585" diaginertia="0.0151074 0.133886 0.133886"/>
        <joint name="shoulder_lift_joint"/>
        <geom name="upper_arm_col" fromto="0 0 0.13585 -0.425 0 0.13585" size="0.054"/>
        <body name="forearm_link" pos="-0.425 0 0">
          <inertial mass="2.275" pos="-0.19613 0 0.01615" diaginertia="0.004095 0.0311796 0.0311796"/>
          <joint name="elbow_joint" class="ur5_elbow"/>
          <geom name="elbow_col" class="ur5_joint_housing" fromto="0 0 0.01615 0 0 0.1" size="0.05"/>
          <geom name="forearm_col" fromto="0 0 0.01615 -0.39225 0 0.01615" size="0.045"/>
          <body name="wrist_1_link" pos="-0.39225 0 0">
            <inertial mass="1.219" pos="0 0 0.10915" diaginertia="0.0021942 0.0021942 0.0025599"/>
            <joint name="wrist_1_joint" class="ur5_wrist"/>
            <geom name="wrist_1_col" class="ur5_joint_housing" fromto="0 0 0.035 0 0 0.10915" size="0.042"/>
            <body name="wrist_2_link" pos="0 0 0.10915" quat="0.7071067811865476 0.7071067811865476 0 0">
              <inertial mass="1.219" pos="0 0 0.09465" diaginertia="0.0021942 0.0021942 0.0025599"/>
              <joint name="wrist_2_joint" class="ur5_wrist"/>
              <geom name="wrist_2_col" class="ur5_joint_housing" fromto="0 0 0.0 0 0 0.05" size="0.042"/>
              <body name="wrist_3_link" pos="0 0 0.09465" quat="0.7071067811865476 -0.7071067811865476 0 0">
                <inertial mass="0.1879" pos="0 0 0.1" diaginertia="0.0003 0.0003 0.0001"/>
                <joint name="wrist_3_joint" class="ur5_wrist"/>
                <geom name="wrist_3_col" class="ur5_joint_housing" fromto="0 0 0.0 0 0 0.06" size="0.042"/>
                <!-- the flange (DH frame 6) and the report's tool: 0.15 m along the flange z axis -->
                <body name="tool0" pos="0 0 0.0823">
                  <inertial mass="0.2" pos="0 0 0.075" diaginertia="0.0004 0.0004 0.0001"/>
                  <geom name="tool_col" class="ur5_tool" fromto="0 0 0 0 0 0.15" size="0.03"/>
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
</mujoco>
