# A moveit_msgs/PlanningScene with a cone (shape_msgs/SolidPrimitive type 4), which MuJoCo 2.2 has
# not: the benchmark counts the problem as invalid, with the reader's message.
name: shelf_with_cone
world:
  collision_objects:
    - header:
        frame_id: world
      id: cone
      primitives:
        - type: 4
          dimensions: [0.3, 0.1]
      primitive_poses:
        - position: {x: 0.5, y: 0.5, z: 0.15}
          orientation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}
      operation: 0
