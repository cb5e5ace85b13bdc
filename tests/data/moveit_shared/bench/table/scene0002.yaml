# A moveit_msgs/PlanningScene for ../shared/models/ur5_robotiq85 (the base_link at z = 0.9144 m,
# yaw 1.57 in the world), written from the message definitions in MotionBenchMaker's style:
# points and quaternions (x, y, z, w) as sequences, primitive types by name, box dimensions
# full sizes, a cylinder [height, radius]; the robot_state names the arm's and the gripper's joints.
# MotionBenchMaker's layout (bench/<scenario>/sceneNNNN.yaml + requestNNNN.yaml).
# The table and its block at x = -0.1 m.
name: ur5r_table
robot_model_name: ur5_robotiq_85
is_diff: false
robot_state:
  joint_state:
    header: {frame_id: world}
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint, robotiq_85_left_knuckle_joint, robotiq_85_right_knuckle_joint, robotiq_85_left_inner_knuckle_joint, robotiq_85_right_inner_knuckle_joint, robotiq_85_left_finger_tip_joint, robotiq_85_right_finger_tip_joint]
    position: [0.0, -1.57, 0.0, -1.57, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  multi_dof_joint_state: {joint_names: [], transforms: []}
  attached_collision_objects: []
  is_diff: false
world:
  collision_objects:
    - header: {frame_id: world}
      id: table
      primitives:
        - {type: box, dimensions: [1.6, 1.6, 0.05]}
      primitive_poses:
        - {position: [0.0, 0.2, 0.875], orientation: [0.0, 0.0, 0.0, 1.0]}
      operation: 0
    - header: {frame_id: world}
      id: block
      primitives:
        - {type: box, dimensions: [0.25, 0.25, 0.35]}
      primitive_poses:
        - {position: [-0.1, 0.6, 1.075], orientation: [0.0, 0.0, 0.0, 1.0]}
      operation: 0
