# Writes the fixtures of this folder (python3 make_fixtures.py tests/data/moveit_shared).
import math, os, sys
out = sys.argv[1]
ARM = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
       "wrist_2_joint", "wrist_3_joint"]
GRIP = ["robotiq_85_left_knuckle_joint", "robotiq_85_right_knuckle_joint",
        "robotiq_85_left_inner_knuckle_joint", "robotiq_85_right_inner_knuckle_joint",
        "robotiq_85_left_finger_tip_joint", "robotiq_85_right_finger_tip_joint"]

def f(x): return repr(float(x))
def seq(v): return "[" + ", ".join(f(x) for x in v) + "]"

def box(dims, pos, quat=(0, 0, 0, 1)): return ("box", dims, pos, quat)
def cyl(h, r, pos, quat=(0, 0, 0, 1)): return ("cylinder", (h, r), pos, quat)
def sph(r, pos): return ("sphere", (r,), pos, (0, 0, 0, 1))

def obj(id, prims, frame="world", pose=None):
    s = f"    - header: {{frame_id: {frame}}}\n      id: {id}\n"
    if pose:
        s += f"      pose:\n        position: {seq(pose[0])}\n        orientation: {seq(pose[1])}\n"
    s += "      primitives:\n"
    for t, d, p, q in prims: s += f"        - {{type: {t}, dimensions: {seq(d)}}}\n"
    s += "      primitive_poses:\n"
    for t, d, p, q in prims: s += f"        - {{position: {seq(p)}, orientation: {seq(q)}}}\n"
    s += "      operation: 0\n"
    return s

def scene(name, comment, objects, q=(0, -1.57, 0, -1.57, 0, 0)):
    s = "".join("# " + l + "\n" for l in comment)
    s += f"name: {name}\nrobot_model_name: ur5_robotiq_85\nis_diff: false\nrobot_state:\n"
    s += "  joint_state:\n    header: {frame_id: world}\n"
    s += "    name: [" + ", ".join(ARM + GRIP) + "]\n"
    s += "    position: " + seq(list(q) + [0] * 6) + "\n"
    s += "  multi_dof_joint_state: {joint_names: [], transforms: []}\n"
    s += "  attached_collision_objects: []\n  is_diff: false\n"
    s += "world:\n  collision_objects:\n" + "".join(objects)
    return s

def request(comment, start, goals):
    s = "".join("# " + l + "\n" for l in comment)
    s += "group_name: manipulator\nplanner_id: RRTConnect\nallowed_planning_time: 60.0\n"
    s += "num_planning_attempts: 1\nmax_velocity_scaling_factor: 1.0\n"
    s += "max_acceleration_scaling_factor: 1.0\n"
    s += "workspace_parameters:\n  header: {frame_id: world}\n"
    s += "  min_corner: [-1.0, -1.0, -1.0]\n  max_corner: [1.0, 1.0, 1.0]\n"
    s += "start_state:\n  joint_state:\n    header: {frame_id: world}\n"
    s += "    name: [" + ", ".join(ARM + GRIP) + "]\n"
    s += "    position: " + seq(list(start) + [0] * 6) + "\n"
    s += "  is_diff: false\n"
    s += "goal_constraints:\n"
    for g in goals:
        s += "  - name: goal\n    joint_constraints:\n"
        for n, v in zip(ARM, g):
            s += (f"      - {{joint_name: {n}, position: {f(v)}, tolerance_above: 0.001, "
                  f"tolerance_below: 0.001, weight: 1.0}}\n")
    return s

r2 = math.sqrt(0.5)
QX = (r2, 0, 0, r2)  # a quarter turn about x: a cylinder along y
QY = (0, r2, 0, r2)  # about y: along x
hdr = ["A moveit_msgs/PlanningScene for ../shared/models/ur5_robotiq85 (the base_link at z = 0.9144 m,",
       "yaw 1.57 in the world), written from the message definitions in MotionBenchMaker's style:",
       "points and quaternions (x, y, z, w) as sequences, primitive types by name, box dimensions",
       "full sizes, a cylinder [height, radius]; the robot_state names the arm's and the gripper's joints."]
table_top = [obj("table", [box((1.6, 1.6, 0.05), (0.0, 0.2, 0.875))])]
def table_scene(block_x=0.0):
    return table_top + [obj("block", [box((0.25, 0.25, 0.35), (block_x, 0.6, 1.075))])]
shelf_objs = table_top + [obj("shelf", [
    box((0.4, 0.8, 0.02), (0, 0, 0.01)), box((0.4, 0.8, 0.02), (0, 0, 0.35)),
    box((0.4, 0.8, 0.02), (0, 0, 0.70)), box((0.4, 0.02, 0.72), (0, 0.4, 0.36)),
    box((0.4, 0.02, 0.72), (0, -0.4, 0.36)), box((0.02, 0.8, 0.72), (0.2, 0, 0.36))],
    pose=((0.75, 0.0, 0.9), (0, 0, 0, 1)))]
cage_objs = table_top + [obj("cage", [
    cyl(1.2, 0.03, (0.55, 0.55, 0.3)), cyl(1.2, 0.03, (0.55, -0.55, 0.3)),
    cyl(1.2, 0.03, (-0.55, 0.55, 0.3)), cyl(1.2, 0.03, (-0.55, -0.55, 0.3)),
    cyl(1.1, 0.02, (0.55, 0.0, 0.45), QX), cyl(1.1, 0.02, (-0.55, 0.0, 0.45), QX),
    cyl(1.1, 0.02, (0.0, -0.55, 0.45), QY),
    box((1.2, 1.2, 0.02), (0.0, 0.0, 1.25))], frame="base_link")]
lidbox_objs = table_top + [
    obj("box", [box((0.4, 0.4, 0.02), (0, 0, 0.01)), box((0.4, 0.02, 0.3), (0, 0.19, 0.15)),
                box((0.4, 0.02, 0.3), (0, -0.19, 0.15)), box((0.02, 0.36, 0.3), (0.19, 0, 0.15)),
                box((0.02, 0.36, 0.3), (-0.19, 0, 0.15))],
        pose=((0.0, 0.65, 0.9), (0, 0, 0, 1))),
    obj("lid", [box((0.44, 0.44, 0.02), (0.0, 0.65, 1.211))])]
S = dict(
  table=scene("ur5r_table", hdr + ["A table under the robot and a block on it between the start and goal."], table_scene()),
  shelf=scene("ur5r_shelf", hdr + ["A shelf of three boards (one object, its pose composed with the boards')."], shelf_objs),
  cage=scene("ur5r_cage", hdr + ["A cage of posts, bars and a roof in the robot's base_link frame, on a table in the world."], cage_objs),
  box_with_lid=scene("ur5r_box_with_lid", hdr + ["An open box on the table and its lid (a box primitive) on it."], lidbox_objs),
)
G = globals().get("GOALS", {})
os.makedirs(out, exist_ok=True)
for k, v in S.items(): open(f"{out}/{k}_scene.yaml", "w").write(v)
rq = ["A moveit_msgs/MotionPlanRequest for ../shared/models/ur5_robotiq85 in MotionBenchMaker's style:",
      "the start_state names the arm's 6 joints and the gripper's 6, the goal is joint_constraints."]
LOW = (-1.35, 1.8, -2.05, -1.57, 0.0)
OUT = (-1.3, 1.3, -1.57, -1.57, 0.0)
SH_LOW = (-1.57, -1.1, 1.9, -0.8, 1.57, 0.0)
SH_UP = (-1.57, -1.6, 1.6, 0.0, 1.57, 0.0)
R = dict(
  table=request(rq + ["From one side of the block on the table to the other, low: around or over it."], (1.0,) + LOW, [(-1.0,) + LOW]),
  shelf=request(rq + ["From the robot's other side into the shelf's lower compartment, the gripper level."], (1.57,) + OUT, [SH_LOW]),
  cage=request(rq + ["Inside the cage, from under one bar to under the one opposite."], (0.0,) + LOW, [(3.0,) + LOW]),
  box_with_lid=request(rq + ["From one side of the lidded box to the other."], (1.0,) + LOW, [(-1.0,) + LOW]),
)
for k, v in R.items(): open(f"{out}/{k}_request.yaml", "w").write(v)
b = f"{out}/bench"
os.makedirs(b + "/table", exist_ok=True); os.makedirs(b + "/shelf", exist_ok=True)
bh = ["MotionBenchMaker's layout (bench/<scenario>/sceneNNNN.yaml + requestNNNN.yaml)."]
for i, bx in enumerate((0.0, -0.1, 0.1)):
    open(f"{b}/table/scene{i+1:04d}.yaml", "w").write(scene("ur5r_table", hdr + bh + [f"The table and its block at x = {bx} m."], table_scene(bx)))
    open(f"{b}/shelf/scene{i+1:04d}.yaml", "w").write(scene("ur5r_shelf", hdr + bh + ["The shelf."], shelf_objs))
open(f"{b}/table/request0001.yaml", "w").write(request(rq + ["Around the block, low."], (1.0,) + LOW, [(-1.0,) + LOW]))
open(f"{b}/table/request0002.yaml", "w").write(request(rq + ["START IN COLLISION: the upper arm down through the table (counted invalid)."], (0.0, 0.5, 0.0, 0.0, 0.0, 0.0), [(-1.0,) + LOW]))
open(f"{b}/table/request0003.yaml", "w").write(request(rq + ["From low on one side to reaching out on the other."], (1.0,) + LOW, [(-1.0,) + OUT]))
open(f"{b}/shelf/request0001.yaml", "w").write(request(rq + ["Into the lower compartment."], (1.57,) + OUT, [SH_LOW]))
open(f"{b}/shelf/request0002.yaml", "w").write(request(rq + ["Into the upper compartment."], (1.57,) + OUT, [SH_UP]))
open(f"{b}/shelf/request0003.yaml", "w").write(request(rq + ["From the lower compartment to the upper one."], SH_LOW, [SH_UP]))
