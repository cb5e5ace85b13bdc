# A moveit_msgs/MotionPlanRequest for ur5_cell_scene.yaml whose goal is a pose of a link: one
# moveit_msgs/PositionConstraint (the point target_point_offset of wrist_3_link, in that link's
# frame, inside a sphere: constraint_region.primitives[0], type 2 = SPHERE, dimensions [radius],
# centred at primitive_poses[0].position in header.frame_id) and one OrientationConstraint (the
# link's orientation, x, y, z, w, in header.frame_id, within the absolute axis tolerances). The
# point is mjcf/ur5.xml's tcp site (tool0 is 0.0823 m along wrist_3_link's z, the tcp 0.15 m
# beyond) at q = [-4.2, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802,
# -1.5707963267948966, 0.5].
group_name: manipulator
planner_id: RRTConnect
allowed_planning_time: 5.0
num_planning_attempts: 1
workspace_parameters:
  header: {frame_id: world}
  min_corner: [-1.0, -1.0, -1.0]
  max_corner: [1.0, 1.0, 1.0]
start_state:
  joint_state:
    header: {frame_id: world}
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint]
    position: [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802,
               -1.5707963267948966, 0.0]
goal_constraints:
  - name: tcp_pose
    position_constraints:
      - header: {frame_id: world}
        link_name: wrist_3_link
        target_point_offset: [0.0, 0.0, 0.2323]
        constraint_region:
          primitives:
            - {type: sphere, dimensions: [0.001]}
          primitive_poses:
            - position: [0.36929019335814023, -0.43388004152398263, 0.30958913512295716]
              orientation: [0.0, 0.0, 0.0, 1.0]
        weight: 1.0
    orientation_constraints:
      - header: {frame_id: world}
        link_name: wrist_3_link
        orientation: [0.0061944505768918856, -0.99998081420697793, 0.0, 0.0]
        absolute_x_axis_tolerance: 0.01
        absolute_y_axis_tolerance: 0.01
        absolute_z_axis_tolerance: 0.01
        weight: 1.0
