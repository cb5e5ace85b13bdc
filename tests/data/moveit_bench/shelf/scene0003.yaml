# A moveit_msgs/PlanningScene as `ros2 topic echo` writes it (points and quaternions as
# mappings, primitive types as shape_msgs/SolidPrimitive numbers: 1 box, 2 sphere, 3 cylinder):
# a shelf whose object pose is composed with each primitive's, and a ball.
name: shelf
world:
  collision_objects:
    - header:
        frame_id: world
      id: shelf
      pose:
        position: {x: 0.0, y: 0.6, z: 0.0}
        orientation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}
      primitives:
        - type: 1
          dimensions: [0.8, 0.3, 0.02]
        - type: 1
          dimensions: [0.8, 0.3, 0.02]
      primitive_poses:
        - position: {x: 0.0, y: 0.0, z: 0.3}
          orientation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}
        - position: {x: 0.0, y: 0.0, z: 0.7}
          orientation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}
      operation: 0
    - header:
        frame_id: world
      id: ball
      primitives:
        - type: 2
          dimensions: [0.05]
      primitive_poses:
        - position: {x: -0.5, y: -0.5, z: 0.3}
          orientation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}
      operation: 0
