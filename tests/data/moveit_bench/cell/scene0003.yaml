# A moveit_msgs/PlanningScene for the project's UR5 (mjcf/ur5.xml), written from the message
# definitions in the style MotionBenchMaker and robowflex write (points and quaternions as
# sequences, quaternions x, y, z, w; primitive types by name): the seed workspace's table, post
# and frame as boxes and cylinders, and a lid on the frame in the frame of the robot's base.
name: ur5_cell
robot_model_name: ur5
is_diff: false
robot_state:
  joint_state:
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint, finger_joint]
    position: [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802,
               -1.5707963267948966, 0.0, 0.0]
  attached_collision_objects: []
world:
  collision_objects:
    - header: {frame_id: world}
      id: table
      primitives:
        - type: box
          dimensions: [1.6, 1.2, 0.04]
      primitive_poses:
        - position: [0.0, 0.0, -0.03]
          orientation: [0.0, 0.0, 0.0, 1.0]
    - header: {frame_id: world}
      id: post
      pose:
        position: [0.45, 0.0, 0.0]
        orientation: [0.0, 0.0, 0.0, 1.0]
      primitives:
        - type: cylinder
          dimensions: [0.46, 0.07]
      primitive_poses:
        - position: [0.0, 0.0, 0.23]
          orientation: [0.0, 0.0, 0.0, 1.0]
    - header: {frame_id: world}
      id: cage
      primitives:
        - {type: cylinder, dimensions: [1.3, 0.06]}
        - {type: cylinder, dimensions: [1.3, 0.06]}
        - {type: cylinder, dimensions: [1.3, 0.06]}
        - {type: cylinder, dimensions: [1.3, 0.06]}
      primitive_poses:
        - {position: [0.75, 0.55, 0.45], orientation: [0, 0, 0, 1]}
        - {position: [0.75, -0.55, 0.45], orientation: [0, 0, 0, 1]}
        - {position: [-0.75, 0.55, 0.45], orientation: [0, 0, 0, 1]}
        - {position: [-0.75, -0.55, 0.45], orientation: [0, 0, 0, 1]}
    - header: {frame_id: base_link}
      id: lid
      primitives:
        - type: box
          dimensions: [1.6, 1.2, 0.02]
      primitive_poses:
        - position: [0.0, 0.0, 1.12]
          # a quarter turn about z, unit to 1e-9 (normalised on reading)
          orientation: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
