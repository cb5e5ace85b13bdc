# A moveit_msgs/MotionPlanRequest for ur5_cell_scene.yaml whose goal has wrist_3_joint 0.0005 rad
# beyond its upper limit (2 pi in mjcf/ur5.xml), within its tolerance_below of 0.001: the goal
# region reaches inside the limits, and the limit is planned to.
group_name: manipulator
start_state:
  joint_state:
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint]
    position: [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802,
               -1.5707963267948966, 0.0]
goal_constraints:
  - name: on_the_limit
    joint_constraints:
      - {joint_name: shoulder_pan_joint, position: -4.799655442984406, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: shoulder_lift_joint, position: -1.3962634015954636, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: elbow_joint, position: 1.3089969389957472, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_1_joint, position: -1.4835298641951802, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_2_joint, position: -1.5707963267948966, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
      - {joint_name: wrist_3_joint, position: 6.2836853071795862, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1.0}
