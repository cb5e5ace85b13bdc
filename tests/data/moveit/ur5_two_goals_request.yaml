# A moveit_msgs/MotionPlanRequest for ur5_cell_scene.yaml with two goal constraint sets (any of
# them is the goal, as MotionPlanRequest.goal_constraints says): the first puts the forearm into
# the post (in collision), the second is free (ur5_cell_request.yaml's goal).
group_name: manipulator
planner_id: RRTConnect
allowed_planning_time: 5.0
num_planning_attempts: 1
max_velocity_scaling_factor: 1.0
max_acceleration_scaling_factor: 1.0
start_state:
  joint_state:
    header: {frame_id: world}
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint]
    position: [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802,
               -1.5707963267948966, 0.0]
goal_constraints:
  - name: into_the_post
    joint_constraints:
      - {joint_name: shoulder_pan_joint, position: 3.141592653589793, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: shoulder_lift_joint, position: 0.0, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: elbow_joint, position: 0.0, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_1_joint, position: -1.5707963267948966, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_2_joint, position: -1.5707963267948966, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_3_joint, position: 0.0, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
  - name: free
    joint_constraints:
      - {joint_name: shoulder_pan_joint, position: -4.799655442984406, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: shoulder_lift_joint, position: -1.3962634015954636, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: elbow_joint, position: 1.3089969389957472, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_1_joint, position: -1.4835298641951802, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_2_joint, position: -1.5707963267948966, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_3_joint, position: 0.0, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
path_constraints: {name: ""}
