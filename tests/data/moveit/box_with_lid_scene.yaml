# A moveit_msgs/PlanningScene for the project's UR5 (mjcf/ur5.xml), written from the message
# definitions: a bin (an open box as a shape_msgs/Mesh: bottom and four walls, no top, concave)
# with a lid (a box primitive) on it, the object turned 30 degrees about z; a floor and a wall as
# shape_msgs/Plane (coef [a, b, c, d]: a x + b y + c z + d = 0; the floor's not normalised, the
# wall's normal pointing away from the robot); a post. box_with_lid.scene and
# box_with_lid_old.scene are the same world in MoveIt's .scene text.
name: box_with_lid
robot_state:
  joint_state:
    name: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint]
    position: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]
world:
  collision_objects:
    - header: {frame_id: world}
      id: bin
      pose:
        position: [0.5, 0.3, 0.0]
        orientation: [0.0, 0.0, 0.25881904510252074, 0.9659258262890683]
      primitives:
        - {type: box, dimensions: [0.3, 0.3, 0.01]}
      primitive_poses:
        - {position: [0.0, 0.0, 0.205], orientation: [0, 0, 0, 1]}
      meshes:
        - vertices:
            - {x: -0.15, y: -0.15, z: -0.1}
            - {x: 0.15, y: -0.15, z: -0.1}
            - {x: 0.15, y: 0.15, z: -0.1}
            - {x: -0.15, y: 0.15, z: -0.1}
            - {x: -0.15, y: -0.15, z: 0.1}
            - {x: 0.15, y: -0.15, z: 0.1}
            - {x: 0.15, y: 0.15, z: 0.1}
            - {x: -0.15, y: 0.15, z: 0.1}
          triangles:
            - {vertex_indices: [0, 2, 1]}
            - {vertex_indices: [0, 3, 2]}
            - {vertex_indices: [0, 1, 5]}
            - {vertex_indices: [0, 5, 4]}
            - {vertex_indices: [1, 2, 6]}
            - {vertex_indices: [1, 6, 5]}
            - {vertex_indices: [2, 3, 7]}
            - {vertex_indices: [2, 7, 6]}
            - {vertex_indices: [3, 0, 4]}
            - {vertex_indices: [3, 4, 7]}
      mesh_poses:
        - {position: [0.0, 0.0, 0.1], orientation: [0, 0, 0, 1]}
    - header: {frame_id: world}
      id: floor
      planes:
        - coef: [0.0, 0.0, 2.0, 0.2]
      plane_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
    - header: {frame_id: world}
      id: wall
      planes:
        - coef: [0.0, -1.0, 0.0, -0.8]
      plane_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
    - header: {frame_id: world}
      id: post
      primitives:
        - {type: cylinder, dimensions: [0.6, 0.05]}
      primitive_poses:
        - {position: [-0.5, 0.5, 0.3], orientation: [0, 0, 0, 1]}
