# A moveit_msgs/MotionPlanRequest for ../shared/models/ur5_robotiq85 in MotionBenchMaker's style:
# the start_state names the arm's 6 joints and the gripper's 6, the goal is joint_constraints.
# Into the lower compartment.
group_name: manipulator
planner_id: RRTConnect
allowed_planning_time: 60.0
num_planning_attempts: 1
max_velocity_scaling_factor: 1.0
max_acceleration_scaling_factor: 1.0
workspace_parameters:
  header: {frame_id: world}
  min_corner: [-1.0, -1.0, -1.0]
  max_corner: [1.0, 1.0, 1.0]
start_state:
  joint_state:
    header: {frame_id: world}
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint, robotiq_85_left_knuckle_joint, robotiq_85_right_knuckle_joint, robotiq_85_left_inner_knuckle_joint, robotiq_85_right_inner_knuckle_joint, robotiq_85_left_finger_tip_joint, robotiq_85_right_finger_tip_joint]
    position: [1.57, -1.3, 1.3, -1.57, -1.57, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  is_diff: false
goal_constraints:
  - name: goal
    joint_constraints:
      - {joint_name: shoulder_pan_joint, position: -1.57, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: shoulder_lift_joint, position: -1.1, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: elbow_joint, position: 1.9, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_1_joint, position: -0.8, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_2_joint, position: 1.57, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_3_joint, position: 0.0, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
