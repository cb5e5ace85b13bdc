# A moveit_msgs/MotionPlanRequest (MotionBenchMaker's style): its scene holds a cone (cannot be read).
group_name: manipulator
planner_id: RRTConnect
allowed_planning_time: 5.0
num_planning_attempts: 1
start_state:
  joint_state:
    header: {frame_id: world}
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint, finger_joint]
    position: [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802, -1.5707963267948966, 0.0, 0.0]
goal_constraints:
  - name: goal
    joint_constraints:
      - {joint_name: shoulder_pan_joint, position: -1.0471975511965976, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: shoulder_lift_joint, position: -1.3962634015954636, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: elbow_joint, position: 1.3089969389957472, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_1_joint, position: -1.4835298641951802, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_2_joint, position: -1.5707963267948966, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_3_joint, position: 0.0, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
