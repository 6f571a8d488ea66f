#!/usr/bin/python3
"""Generate duet's robot: models/duet.urdf, models/duet_scene.xml and models/home_pose.yaml.

The URDF is written from the parameter tables below (the arms are mirrored in code); the MJCF scene is
then written FROM THE URDF read back, so the URDF stays the single source of kinematics, inertia and
limits. Standard library only (xml.etree).

    /usr/bin/python3 models/tools/gen_robot.py [--out DIR]     (default: the models/ folder)

Conventions (docs/robot.md):
  * base_link: x forward, z up, origin on the floor midway between the wheel contact points.
  * every link frame is parallel to base_link's at q = 0 (all joint origins have rpy = 0); the arms
    hang straight down at q = 0.
  * the left arm is the mirror image of the right one (y -> -y). A joint axis a of the right arm becomes
    (-a_x, a_y, -a_z) on the left, so that equal joint values give mirror-image poses.
  * inertias are computed from the primitive shapes that also serve as visual and collision geometry,
    each with its own mass (uniform density per shape).
"""

import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

ROBOT_NAME = "duet"

# --------------------------------------------------------------------------------------------------
# small 3-D helpers (row-major 3x3 lists)


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_t(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rpy_to_mat(rpy):
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll)
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def mat_to_rpy(m):
    # inverse of rpy_to_mat (pitch in [-pi/2, pi/2])
    p = math.asin(max(-1.0, min(1.0, -m[2][0])))
    if abs(math.cos(p)) > 1e-9:
        r = math.atan2(m[2][1], m[2][2])
        y = math.atan2(m[1][0], m[0][0])
    else:  # gimbal lock: put everything in yaw
        r = 0.0
        y = math.atan2(-m[0][1], m[1][1])
    return (r, p, y)


def mat_to_quat(m):
    # (w, x, y, z), w >= 0
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = (0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2
        q = ((m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s)
    elif m[1][1] > m[2][2]:
        s = math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2
        q = ((m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s)
    else:
        s = math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2
        q = ((m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s)
    if q[0] < 0:
        q = tuple(-c for c in q)
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def fmt(x):
    """Numbers as the files show them: up to 10 significant digits, no '-0'."""
    if abs(x) < 1e-15:  # rounding noise of the rotations, e.g. cos(pi/2)
        x = 0.0
    s = "%.10g" % x
    if s in ("-0", "-0.0"):
        s = "0"
    return s


def fmt_vec(v):
    return " ".join(fmt(c) for c in v)


def fmt_exact_vec(v):
    """Quaternions of frames and inertias at full precision (repr), so that MuJoCo's site and body
    rotations equal the URDF's rpy to 1e-16, not to the 1e-6 of fmt (core/MuJoCo check, 1e-9)."""
    def exact(c):
        text = "0" if c == 0 else repr(float(c))
        return text[:-2] if text.endswith(".0") else text
    return " ".join(exact(c) for c in v)


# --------------------------------------------------------------------------------------------------
# primitive shapes: geometry + mass -> inertia about the shape's centre, in the shape's frame

# rotations that lay a URDF cylinder (axis z) along x or y
ALONG_X = (0.0, math.pi / 2, 0.0)
ALONG_Y = (math.pi / 2, 0.0, 0.0)
ALONG_Z = (0.0, 0.0, 0.0)


class Shape:
    """A box (size = full lengths), cylinder (radius, length) or sphere (radius) at (xyz, rpy) in the link
    frame. `mass` > 0 contributes to the link inertia; `contact` says whether the shape is also a collision
    geometry."""

    def __init__(self, kind, size, xyz=(0, 0, 0), rpy=ALONG_Z, mass=0.0, contact=True, rgba=None):
        self.kind, self.size, self.xyz, self.rpy = kind, tuple(size), tuple(xyz), tuple(rpy)
        self.mass, self.contact, self.rgba = mass, contact, rgba

    def inertia_local(self):
        m = self.mass
        if self.kind == "box":
            a, b, c = self.size
            return [m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12]
        if self.kind == "cylinder":
            r, h = self.size
            i_side = m * (3 * r * r + h * h) / 12
            return [i_side, i_side, m * r * r / 2]
        if self.kind == "sphere":
            (r,) = self.size
            return [2 * m * r * r / 5] * 3
        raise ValueError(self.kind)

    def mirrored(self):
        x, y, z = self.xyz
        r, p, yaw = self.rpy
        # the shapes are symmetric about their own planes: mirroring the frame = negate roll and yaw
        return Shape(self.kind, self.size, (x, -y, z), (-r, p, -yaw), self.mass, self.contact, self.rgba)


def link_inertial(shapes):
    """Mass, centre of mass and inertia about the COM (in the link frame) of a set of shapes."""
    mass = sum(s.mass for s in shapes)
    if mass <= 0:
        return 0.0, (0, 0, 0), [[0] * 3 for _ in range(3)]
    com = [sum(s.mass * s.xyz[i] for s in shapes) / mass for i in range(3)]
    inertia = [[0.0] * 3 for _ in range(3)]
    for s in shapes:
        if s.mass <= 0:
            continue
        rot = rpy_to_mat(s.rpy)
        d = s.inertia_local()
        local = [[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]
        rotated = mat_mul(mat_mul(rot, local), mat_t(rot))
        # parallel axis: I += m (|r|^2 E - r r^T), r from the link COM to the shape centre
        r = [s.xyz[i] - com[i] for i in range(3)]
        r2 = sum(c * c for c in r)
        for i in range(3):
            for j in range(3):
                inertia[i][j] += rotated[i][j] + s.mass * ((r2 if i == j else 0.0) - r[i] * r[j])
    return mass, com, inertia


# --------------------------------------------------------------------------------------------------
# the robot's parameter tables

GREY = (0.55, 0.57, 0.60, 1)
DARK = (0.18, 0.19, 0.21, 1)
WHITE = (0.88, 0.89, 0.90, 1)
BLUE = (0.20, 0.40, 0.75, 1)
ORANGE = (0.90, 0.50, 0.15, 1)
SKIN = (0.80, 0.70, 0.60, 1)

WHEEL_RADIUS = 0.10
TRACK = 0.50
CASTER_RADIUS = 0.04
CASTER_X = 0.22

UPPER_ARM = 0.30   # shoulder to elbow
FOREARM = 0.28     # elbow to wrist
PALM = 0.12        # wrist to palm centre

# (name, parent, child, type, xyz of the joint in the parent frame, axis, lower, upper, effort, velocity,
#  damping, friction). Continuous joints ignore lower/upper. The torso and shoulder-girdle ranges are
#  narrow on purpose: with wider ones the torso carries both hands anywhere the Table I sine goes, and
#  SPEC §1 wants the sine to leave the workspace (docs/robot.md, "Reach").
BODY_JOINTS = [
    ("wheel_left", "base_link", "wheel_left_link", "continuous", (0, TRACK / 2, WHEEL_RADIUS), (0, 1, 0),
     0, 0, 30.0, 8.0, 0.05, 0.0),
    ("wheel_right", "base_link", "wheel_right_link", "continuous", (0, -TRACK / 2, WHEEL_RADIUS), (0, 1, 0),
     0, 0, 30.0, 8.0, 0.05, 0.0),
    ("torso_yaw", "base_link", "torso_lower", "revolute", (0, 0, 0.34), (0, 0, 1),
     -0.8, 0.8, 150.0, 2.0, 1.0, 0.2),
    ("torso_pitch", "torso_lower", "torso_pitch_link", "revolute", (0, 0, 0.36), (0, 1, 0),
     -0.15, 0.25, 300.0, 1.5, 1.0, 0.2),
    ("torso_roll", "torso_pitch_link", "chest", "revolute", (0, 0, 0), (1, 0, 0),
     -0.2, 0.2, 300.0, 1.5, 1.0, 0.2),
    ("head_tilt", "chest", "head", "revolute", (0, 0, 0.56), (0, 1, 0),
     -0.5, 1.0, 15.0, 3.0, 0.1, 0.02),
]

# Right arm; the left one is its mirror image. Axis (0,-1,0): positive = forward / flexion.
ARM_JOINTS = [
    ("shoulder_yaw", "chest", "girdle", "revolute", (0, -0.10, 0.50), (0, 0, 1), -0.3, 0.3, 100.0, 2.0, 0.5, 0.1),
    ("shoulder_pitch", "girdle", "shoulder_link", "revolute", (0, -0.10, 0), (0, -1, 0), -1.0, 2.8, 100.0, 3.0, 0.5, 0.1),
    ("shoulder_roll", "shoulder_link", "shoulder_roll_link", "revolute", (0, 0, 0), (1, 0, 0), -1.8, 0.6, 80.0, 3.0, 0.5, 0.1),
    ("upper_arm_yaw", "shoulder_roll_link", "upper_arm", "revolute", (0, 0, -0.10), (0, 0, 1), -2.0, 2.0, 50.0, 3.0, 0.3, 0.05),
    ("elbow_pitch", "upper_arm", "elbow_link", "revolute", (0, 0, -(UPPER_ARM - 0.10)), (0, -1, 0), 0.0, 2.5, 60.0, 3.0, 0.3, 0.05),
    ("forearm_yaw", "elbow_link", "forearm", "revolute", (0, 0, -0.10), (0, 0, 1), -2.0, 2.0, 25.0, 4.0, 0.1, 0.02),
    ("wrist_pitch", "forearm", "wrist_link", "revolute", (0, 0, -(FOREARM - 0.10)), (0, -1, 0), -1.2, 1.2, 15.0, 4.0, 0.05, 0.01),
    ("wrist_roll", "wrist_link", "hand", "revolute", (0, 0, 0), (1, 0, 0), -1.0, 1.0, 12.0, 4.0, 0.05, 0.01),
]

# Right arm links (shapes in the link frame); ~9 kg per arm with the hand.
ARM_LINKS = {
    "girdle": [Shape("box", (0.09, 0.12, 0.09), (0, -0.05, 0), mass=1.2, rgba=WHITE)],
    "shoulder_link": [Shape("sphere", (0.06,), mass=1.0, rgba=DARK)],
    "shoulder_roll_link": [Shape("cylinder", (0.05, 0.10), (0, 0, -0.05), mass=1.3, rgba=WHITE)],
    "upper_arm": [Shape("cylinder", (0.045, 0.20), (0, 0, -0.10), mass=2.0, rgba=WHITE),
                  Shape("sphere", (0.05,), (0, 0, -0.20), mass=0.3, rgba=DARK)],
    "elbow_link": [Shape("cylinder", (0.04, 0.10), (0, 0, -0.05), mass=1.0, rgba=WHITE)],
    "forearm": [Shape("cylinder", (0.035, 0.18), (0, 0, -0.09), mass=1.1, rgba=WHITE)],
    "wrist_link": [Shape("sphere", (0.032,), mass=0.3, rgba=DARK)],
}

# The right hand (link "hand" of the right arm): a palm and five fingers. The palm faces +y (towards
# the other hand at home), fingers point along -z, the thumb sits on the +x edge.
PALM_THICK, PALM_WIDTH, PALM_LEN = 0.03, 0.085, 0.10
PALM_TOP = 0.06    # wrist point to the top of the palm
R_HAND = [Shape("cylinder", (0.03, PALM_TOP), (0, 0, -PALM_TOP / 2), mass=0.15, contact=False, rgba=DARK),
          Shape("box", (PALM_WIDTH, PALM_THICK, PALM_LEN), (0, 0, -PALM_TOP - PALM_LEN / 2), mass=0.40,
                rgba=SKIN)]
FINGER_R = 0.009
# (finger, x on the palm's lower edge, proximal length, distal length)
FINGERS = [("index", 0.030, 0.045, 0.035), ("middle", 0.010, 0.050, 0.038),
           ("ring", -0.010, 0.046, 0.035), ("little", -0.030, 0.038, 0.030)]
THUMB_BASE = (PALM_WIDTH / 2 + 0.005, 0.005, -PALM_TOP - 0.03)
THUMB_PROX, THUMB_DIST = 0.040, 0.030

# The left gripper (link "hand" of the left arm): a palm plate and two parallel jaws along x.
GRIP_LEN = 0.07
L_HAND = [Shape("cylinder", (0.03, PALM_TOP), (0, 0, -PALM_TOP / 2), mass=0.15, contact=False, rgba=DARK),
          Shape("box", (PALM_WIDTH + 0.02, PALM_THICK, GRIP_LEN), (0, 0, -PALM_TOP - GRIP_LEN / 2), mass=0.45,
                rgba=GREY)]
JAW = (0.012, 0.035, 0.06)  # x (thickness), y, z (length)
JAW_GAP0 = 0.006            # half gap between the jaws at l_gripper = 0

# base and torso links
# The base stands on three points: the wheels and the front caster. The battery pack sits low and ahead
# of the axle so that the robot's COM stays in front of the wheels (x ≈ 0.05 m at home) whatever the
# arms do; the rear caster is an anti-tip guard 3 mm above the floor. (Four coplanar contacts would
# make the load split depend on sub-millimetre soft-contact penetrations: the base then rocks between
# the casters and the wheels lose their grip.)
REAR_CASTER_GAP = 0.003
BASE_LINK = [
    Shape("box", (0.50, 0.40, 0.26), (0, 0, 0.20), mass=34.0, rgba=DARK),
    Shape("box", (0.20, 0.30, 0.10), (0.14, 0, 0.12), mass=20.0, contact=False, rgba=DARK),  # batteries
    Shape("box", (0.30, 0.30, 0.02), (0, 0, 0.34), mass=2.0, contact=False, rgba=GREY),
    Shape("sphere", (CASTER_RADIUS,), (CASTER_X, 0, CASTER_RADIUS), mass=0.0, rgba=GREY),
    Shape("sphere", (CASTER_RADIUS,), (-CASTER_X, 0, CASTER_RADIUS + REAR_CASTER_GAP), mass=0.0, rgba=GREY),
]
WHEEL = [Shape("cylinder", (WHEEL_RADIUS, 0.05), (0, 0, 0), ALONG_Y, mass=2.0, rgba=(0.1, 0.1, 0.1, 1))]
TORSO_LINKS = {
    "torso_lower": [Shape("cylinder", (0.07, 0.36), (0, 0, 0.18), mass=6.0, rgba=GREY)],
    "torso_pitch_link": [Shape("cylinder", (0.07, 0.16), (0, 0, 0), ALONG_Y, mass=1.5, rgba=DARK)],
    "chest": [Shape("box", (0.24, 0.34, 0.44), (0, 0, 0.28), mass=14.0, rgba=WHITE),
              Shape("cylinder", (0.035, 0.06), (0, 0, 0.53), mass=0.5, rgba=DARK)],
    "head": [Shape("box", (0.17, 0.20, 0.18), (0.02, 0, 0.11), mass=2.2, rgba=WHITE),
             Shape("box", (0.02, 0.16, 0.07), (0.105, 0, 0.12), mass=0.1, contact=False, rgba=BLUE)],
}
HEAD_CAMERA_XYZ = (0.12, 0, 0.12)


# knee c of the T-N curve (SPEC §1): 0.5 unless a joint says otherwise
TN_KNEE_DEFAULT = 0.5
TN_KNEE = {}


def mirror_axis(a):
    return (-a[0], a[1], -a[2])


def build_robot():
    """The robot as (links, joints): links[name] = list of Shape; joints = list of dicts in tree order."""
    links = {"base_link": BASE_LINK, "wheel_left_link": WHEEL, "wheel_right_link": WHEEL}
    links.update(TORSO_LINKS)
    joints = []

    def joint(name, parent, child, jtype, xyz, axis, lower=0.0, upper=0.0, effort=0.0, velocity=0.0,
              damping=0.0, friction=0.0, mimic=None, rpy=(0, 0, 0)):
        joints.append(dict(name=name, parent=parent, child=child, type=jtype, xyz=xyz, rpy=rpy, axis=axis,
                           lower=lower, upper=upper, effort=effort, velocity=velocity, damping=damping,
                           friction=friction, mimic=mimic))

    for j in BODY_JOINTS:
        joint(*j)
    # the camera frame on the head: x forward (the optical axis), z up
    links["head_rgb"] = []
    joint("head_rgb_joint", "head", "head_rgb", "fixed", HEAD_CAMERA_XYZ, None)

    for side in ("r", "l"):
        mirror = side == "l"

        def name(n):
            return "%s_%s" % (side, n)

        def shapes(lst):
            return [s.mirrored() for s in lst] if mirror else list(lst)

        def xyz(p):
            return (p[0], -p[1], p[2]) if mirror else tuple(p)

        def axis(a):
            return mirror_axis(a) if mirror else tuple(a)

        for link, shape_list in ARM_LINKS.items():
            links[name(link)] = shapes(shape_list)
        for (jn, parent, child, jtype, p, a, lo, hi, eff, vel, damp, fric) in ARM_JOINTS:
            parent_name = parent if parent == "chest" else name(parent)
            joint(name(jn), parent_name, name(child), jtype, xyz(p), axis(a), lo, hi, eff, vel, damp, fric)

        palm_y = PALM_THICK / 2  # palm surface, on the +y side for the right hand
        if side == "r":
            links["r_hand"] = list(R_HAND)
            finger_top = -PALM_TOP - PALM_LEN
            for (f, x, l1, l2) in FINGERS:
                links["r_%s_proximal" % f] = [Shape("cylinder", (FINGER_R, l1), (0, 0, -l1 / 2), mass=0.030,
                                                    rgba=SKIN)]
                links["r_%s_distal" % f] = [Shape("cylinder", (FINGER_R * 0.9, l2), (0, 0, -l2 / 2), mass=0.018,
                                                  rgba=SKIN)]
                # flexion towards the palm side (+y) is a positive rotation about +x
                joint("r_%s_mcp" % f, "r_hand", "r_%s_proximal" % f, "revolute", (x, 0, finger_top), (1, 0, 0),
                      0.0, 1.6, 2.0, 5.0, 0.01, 0.0)
                joint("r_%s_pip" % f, "r_%s_proximal" % f, "r_%s_distal" % f, "revolute", (0, 0, -l1), (1, 0, 0),
                      0.0, 1.8, 1.0, 5.0, 0.005, 0.0)
            # thumb: sticks out along +x; thumb_rot turns it about its own axis (opposition), mcp and ip flex
            # it towards the palm side (+y) about +z
            links["r_thumb_base"] = [Shape("sphere", (0.012,), mass=0.02, rgba=DARK)]
            links["r_thumb_proximal"] = [Shape("cylinder", (FINGER_R + 0.001, THUMB_PROX), (THUMB_PROX / 2, 0, 0),
                                               ALONG_X, mass=0.035, rgba=SKIN)]
            links["r_thumb_distal"] = [Shape("cylinder", (FINGER_R, THUMB_DIST), (THUMB_DIST / 2, 0, 0), ALONG_X,
                                             mass=0.020, rgba=SKIN)]
            joint("r_thumb_rot", "r_hand", "r_thumb_base", "revolute", THUMB_BASE, (1, 0, 0), 0.0, 1.5, 2.0, 5.0,
                  0.01, 0.0)
            joint("r_thumb_mcp", "r_thumb_base", "r_thumb_proximal", "revolute", (0.01, 0, 0), (0, 0, 1), 0.0, 1.2,
                  2.0, 5.0, 0.01, 0.0)
            joint("r_thumb_ip", "r_thumb_proximal", "r_thumb_distal", "revolute", (THUMB_PROX, 0, 0), (0, 0, 1), 0.0,
                  1.4, 1.0, 5.0, 0.005, 0.0)
            # r_ee: palm centre on the palm surface; z out of the palm (+y), x along the fingers (-z)
            ee_xyz = (0, palm_y, -PALM)
            ee_rot = [[0, -1, 0], [0, 0, 1], [-1, 0, 0]]  # columns: x_ee=(0,0,-1), y_ee=(-1,0,0), z_ee=(0,1,0)
        else:
            links["l_hand"] = [s.mirrored() for s in L_HAND]
            jaw_top = -PALM_TOP - GRIP_LEN
            for finger, sign in (("l_finger_a", 1.0), ("l_finger_b", -1.0)):
                links[finger] = [Shape("box", JAW, (sign * (JAW_GAP0 + JAW[0] / 2), 0, -JAW[2] / 2), mass=0.05,
                                       rgba=DARK)]
            joint("l_gripper", "l_hand", "l_finger_a", "prismatic", (0, 0, jaw_top), (1, 0, 0), 0.0, 0.04, 40.0,
                  0.10, 2.0, 0.0)
            joint("l_gripper_mimic", "l_hand", "l_finger_b", "prismatic", (0, 0, jaw_top), (-1, 0, 0), 0.0, 0.04,
                  40.0, 0.10, 2.0, 0.0, mimic=("l_gripper", 1.0, 0.0))
            # l_ee: centre between the jaws; z out of the palm (-y for the left hand), x along the jaws (-z)
            ee_xyz = (0, 0, jaw_top - JAW[2] / 2)
            ee_rot = [[0, 1, 0], [0, 0, -1], [-1, 0, 0]]  # columns: x_ee=(0,0,-1), y_ee=(1,0,0), z_ee=(0,-1,0)
        links[name("ee")] = []
        joint(name("ee_joint"), name("hand"), name("ee"), "fixed", ee_xyz, None, rpy=mat_to_rpy(ee_rot))
    return links, joints


# Home pose (SPEC §1): hands in front of the chest at 1.05 m, 0.53 m ahead of the base origin, palms
# facing each other 0.30 m apart (r_ee at y = -0.15, l_ee at y = +0.15), fingers forward, elbows bent.
# Found by a damped least-squares fit on MuJoCo's kinematics of this model (regularised towards
# shoulder_pitch 0.6, elbow_pitch 1.4), rounded; docs/robot.md lists the resulting hand poses.
HOME_ARM = {
    "r": {"shoulder_yaw": -0.014, "shoulder_pitch": 0.538, "shoulder_roll": 0.076, "upper_arm_yaw": 0.053,
          "elbow_pitch": 1.417, "forearm_yaw": 0.041, "wrist_pitch": -0.386, "wrist_roll": -0.055},
    "l": {"shoulder_yaw": -0.040, "shoulder_pitch": 0.424, "shoulder_roll": 0.117, "upper_arm_yaw": 0.108,
          "elbow_pitch": 1.580, "forearm_yaw": 0.068, "wrist_pitch": -0.441, "wrist_roll": -0.077},
}
HOME_OTHER = {"wheel_left": 0.0, "wheel_right": 0.0, "torso_yaw": 0.0, "torso_pitch": 0.0, "torso_roll": 0.0,
              "head_tilt": 0.6,
              "r_thumb_rot": 0.3, "r_thumb_mcp": 0.2, "r_thumb_ip": 0.2,
              "r_index_mcp": 0.2, "r_index_pip": 0.2, "r_middle_mcp": 0.2, "r_middle_pip": 0.2,
              "r_ring_mcp": 0.2, "r_ring_pip": 0.2, "r_little_mcp": 0.2, "r_little_pip": 0.2,
              "l_gripper": 0.02}


def home_pose(joints):
    home = {}
    for j in joints:
        n = j["name"]
        if j["type"] == "fixed" or j["mimic"]:
            continue
        if n[:2] in ("r_", "l_") and n[2:] in HOME_ARM[n[0]]:
            home[n] = HOME_ARM[n[0]][n[2:]]
        else:
            home[n] = HOME_OTHER[n]
    return home


# --------------------------------------------------------------------------------------------------
# URDF writer


def write_urdf(links, joints, path):
    robot = ET.Element("robot", name=ROBOT_NAME)
    robot.append(ET.Comment(" generated by models/tools/gen_robot.py from its parameter tables; do not edit "))
    materials = {}

    def material_name(rgba):
        key = fmt_vec(rgba)
        if key not in materials:
            materials[key] = "mat%d" % len(materials)
            m = ET.SubElement(robot, "material", name=materials[key])
            ET.SubElement(m, "color", rgba=key)
        return materials[key]

    for shapes in links.values():
        for s in shapes:
            if s.rgba:
                material_name(s.rgba)

    def geometry(parent, s):
        g = ET.SubElement(parent, "geometry")
        if s.kind == "box":
            ET.SubElement(g, "box", size=fmt_vec(s.size))
        elif s.kind == "cylinder":
            ET.SubElement(g, "cylinder", radius=fmt(s.size[0]), length=fmt(s.size[1]))
        else:
            ET.SubElement(g, "sphere", radius=fmt(s.size[0]))

    order = ["base_link"] + [j["child"] for j in joints]
    for name in order:
        shapes = links[name]
        link = ET.SubElement(robot, "link", name=name)
        mass, com, inertia = link_inertial(shapes)
        if mass > 0:
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "origin", xyz=fmt_vec(com), rpy="0 0 0")
            ET.SubElement(inertial, "mass", value=fmt(mass))
            ET.SubElement(inertial, "inertia", ixx=fmt(inertia[0][0]), ixy=fmt(inertia[0][1]),
                          ixz=fmt(inertia[0][2]), iyy=fmt(inertia[1][1]), iyz=fmt(inertia[1][2]),
                          izz=fmt(inertia[2][2]))
        for s in shapes:
            v = ET.SubElement(link, "visual")
            ET.SubElement(v, "origin", xyz=fmt_vec(s.xyz), rpy=fmt_vec(s.rpy))
            geometry(v, s)
            if s.rgba:
                ET.SubElement(v, "material", name=material_name(s.rgba))
        for s in shapes:
            if s.contact:
                c = ET.SubElement(link, "collision")
                ET.SubElement(c, "origin", xyz=fmt_vec(s.xyz), rpy=fmt_vec(s.rpy))
                geometry(c, s)

    for j in joints:
        e = ET.SubElement(robot, "joint", name=j["name"], type=j["type"])
        ET.SubElement(e, "parent", link=j["parent"])
        ET.SubElement(e, "child", link=j["child"])
        ET.SubElement(e, "origin", xyz=fmt_vec(j["xyz"]), rpy=fmt_vec(j["rpy"]))
        if j["type"] == "fixed":
            continue
        ET.SubElement(e, "axis", xyz=fmt_vec(j["axis"]))
        limit = {"effort": fmt(j["effort"]), "velocity": fmt(j["velocity"])}
        if j["type"] != "continuous":
            limit.update(lower=fmt(j["lower"]), upper=fmt(j["upper"]))
        ET.SubElement(e, "limit", **limit)
        ET.SubElement(e, "dynamics", damping=fmt(j["damping"]), friction=fmt(j["friction"]))
        if j["mimic"]:
            src, mult, off = j["mimic"]
            ET.SubElement(e, "mimic", joint=src, multiplier=fmt(mult), offset=fmt(off))
    write_xml(robot, path)


def write_xml(root, path):
    ET.indent(root, space="  ")
    text = '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def write_home_yaml(home, path):
    lines = ["# Home pose of the duet robot (rad; m for l_gripper), generated by models/tools/gen_robot.py.",
             "# Hands in front of the chest, palms facing each other; see docs/robot.md."]
    lines += ["%s: %s" % (n, fmt(v)) for n, v in home.items()]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


# --------------------------------------------------------------------------------------------------
# MJCF writer: reads the URDF back


def parse_urdf(path):
    """The URDF as plain data: links[name] = dict(inertial, visuals, collisions); joints in file order."""
    root = ET.parse(path).getroot()

    def floats(s, default="0 0 0"):
        return tuple(float(c) for c in (s if s is not None else default).split())

    def origin(e):
        o = e.find("origin")
        if o is None:
            return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        return floats(o.get("xyz")), floats(o.get("rpy"))

    def geom(e):
        xyz, rpy = origin(e)
        g = e.find("geometry")[0]
        if g.tag == "box":
            size = floats(g.get("size"))
        elif g.tag == "cylinder":
            size = (float(g.get("radius")), float(g.get("length")))
        elif g.tag == "sphere":
            size = (float(g.get("radius")),)
        else:
            raise ValueError("%s: unsupported geometry <%s>" % (path, g.tag))
        m = e.find("material")
        return dict(kind=g.tag, size=size, xyz=xyz, rpy=rpy, material=m.get("name") if m is not None else None)

    materials = {m.get("name"): m.find("color").get("rgba") for m in root.findall("material")}
    links = {}
    for link in root.findall("link"):
        inertial = None
        i = link.find("inertial")
        if i is not None:
            xyz, rpy = origin(i)
            t = i.find("inertia")
            inertial = dict(xyz=xyz, rpy=rpy, mass=float(i.find("mass").get("value")),
                            I=[float(t.get(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")])
        links[link.get("name")] = dict(inertial=inertial, visuals=[geom(v) for v in link.findall("visual")],
                                       collisions=[geom(c) for c in link.findall("collision")])
    joints = []
    for j in root.findall("joint"):
        xyz, rpy = origin(j)
        limit = j.find("limit")
        dyn = j.find("dynamics")
        mimic = j.find("mimic")
        ax = j.find("axis")
        joints.append(dict(
            name=j.get("name"), type=j.get("type"), parent=j.find("parent").get("link"),
            child=j.find("child").get("link"), xyz=xyz, rpy=rpy,
            axis=floats(ax.get("xyz")) if ax is not None else (1.0, 0.0, 0.0),
            lower=float(limit.get("lower", 0)) if limit is not None else 0.0,
            upper=float(limit.get("upper", 0)) if limit is not None else 0.0,
            effort=float(limit.get("effort", 0)) if limit is not None else 0.0,
            velocity=float(limit.get("velocity", 0)) if limit is not None else 0.0,
            damping=float(dyn.get("damping", 0)) if dyn is not None else 0.0,
            friction=float(dyn.get("friction", 0)) if dyn is not None else 0.0,
            mimic=(mimic.get("joint"), float(mimic.get("multiplier", 1)), float(mimic.get("offset", 0)))
            if mimic is not None else None))
    return materials, links, joints


# contact classes (docs/robot.md): bit 1 = support (floor, table), bit 2 = manipulation (hands, objects).
# Geoms collide when (contype_a & conaffinity_b) or (contype_b & conaffinity_a).
#   floor, table        contype 1  conaffinity 1
#   wheels, casters     contype 1  conaffinity 0   -> the floor (and the table, if driven into it)
#   hands, fingers      contype 2  conaffinity 0   -> objects only (objects use contype 3, conaffinity 3)
#   everything else     no contact (visual only)
def contact_class(link):
    if link.startswith("wheel_"):
        return "wheel"
    if link == "base_link":
        return "caster"
    if link == "r_hand" or link.startswith(("r_thumb", "r_index", "r_middle", "r_ring", "r_little")) \
            or link == "l_hand" or link.startswith("l_finger"):
        return "hand"
    return None


# Self-collision (docs/self_collision.md): the links that carry proxies, the least number of joints
# between two links for their proxies to be paired (2 and less: neighbours, or one link apart, whose
# proxies meet at the joint between them), and link pairs left out by name. Written to
# models/self_collision.yaml, which core reads; the MJCF gets one self-contact geom per proxy and a
# <pair> per pair (test: the plant's pairs are core's, the geoms are core's proxies).
SELF_COLLISION_LINKS = ["chest", "head"] + [side + l for side in ("r_", "l_")
                                            for l in ("upper_arm", "elbow_link", "forearm", "wrist_link", "hand")]
SELF_COLLISION_MIN_CHAIN = 3
SELF_COLLISION_EXCLUDE = []


def self_collision_proxies(links):
    """[(link, k, p0, p1, radius)]: each <collision> primitive of SELF_COLLISION_LINKS as a capsule in
    its link frame (core's rule, collision.hpp): a cylinder on its axis segment, a sphere as itself, a
    box inscribed along its longest side (radius half its smallest side)."""
    out = []
    for name in SELF_COLLISION_LINKS:
        for k, g in enumerate(links[name]["collisions"]):
            R = rpy_to_mat(g["rpy"])
            if g["kind"] == "sphere":
                r, axis, half = g["size"][0], 2, 0.0
            elif g["kind"] == "cylinder":
                r, axis, half = g["size"][0], 2, g["size"][1] / 2
            else:
                size = list(g["size"])
                axis, small = size.index(max(size)), size.index(min(size))
                r = size[small] / 2
                half = max(0.0, size[axis] / 2 - r)
            d = [R[i][axis] * half for i in range(3)]
            p0 = [g["xyz"][i] - d[i] for i in range(3)]
            p1 = [g["xyz"][i] + d[i] for i in range(3)]
            out.append((name, k, p0, p1, r))
    return out


def self_collision_pairs(proxies, joints):
    """Index pairs (a, b), a < b, of the proxies checked: different links at least
    SELF_COLLISION_MIN_CHAIN joints apart in the tree, not excluded by name."""
    adj = {}
    for j in joints:
        adj.setdefault(j["parent"], set()).add(j["child"])
        adj.setdefault(j["child"], set()).add(j["parent"])

    def hops(a, b):
        dist, frontier = {a: 0}, [a]
        while frontier and b not in dist:
            nxt = []
            for x in frontier:
                for y in adj.get(x, ()):
                    if y not in dist:
                        dist[y] = dist[x] + 1
                        nxt.append(y)
            frontier = nxt
        return dist[b]
    excluded = {frozenset(p) for p in SELF_COLLISION_EXCLUDE}
    pairs = []
    for a in range(len(proxies)):
        for b in range(a + 1, len(proxies)):
            la, lb = proxies[a][0], proxies[b][0]
            if la != lb and frozenset((la, lb)) not in excluded and hops(la, lb) >= SELF_COLLISION_MIN_CHAIN:
                pairs.append((a, b))
    return pairs


def write_self_collision_yaml(path):
    with open(path, "w") as f:
        f.write("# Self-collision model of the duet robot (docs/self_collision.md), generated by "
                "models/tools/gen_robot.py.\n"
                "# The links that carry proxies (one capsule per URDF <collision> primitive: a cylinder as the capsule\n"
                "# on its axis, a sphere as itself, a box as the capsule inscribed along its longest side), and the\n"
                "# pairs checked: every two proxies whose links are at least min_chain_distance joints apart in the\n"
                "# URDF tree, less the link pairs under exclude. The MJCF's self-contact geoms are the same capsules.\n")
        f.write("links: [%s]\n" % ", ".join(SELF_COLLISION_LINKS))
        f.write("min_chain_distance: %d\n" % SELF_COLLISION_MIN_CHAIN)
        f.write("exclude: [%s]\n" % ", ".join("[%s, %s]" % p for p in SELF_COLLISION_EXCLUDE))


def write_mjcf(urdf_path, home, path):
    materials, links, joints = parse_urdf(urdf_path)
    urdf_rel = os.path.basename(urdf_path)
    m = ET.Element("mujoco", model=ROBOT_NAME)
    m.append(ET.Comment(" generated by models/tools/gen_robot.py from %s (kinematics, inertia, limits); "
                        "do not edit " % urdf_rel))
    ET.SubElement(m, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    ET.SubElement(m, "option", timestep="0.001", integrator="Euler", cone="pyramidal", gravity="0 0 -9.81")
    # actuator user data = [q̇_max, c] of the T-N curve (SPEC §1), read by sim's plant. njmax sizes
    # MuJoCo 2.2's stack (about 5 njmax² doubles, zeroed by every mj_makeData): 1000 rows are 4 times
    # the most any shipped scenario uses (E2's press: 230); a full buffer stops the run, the failure naming it
    ET.SubElement(m, "size", njmax="1000", nconmax="600", nuser_actuator="2")
    visual = ET.SubElement(m, "visual")
    ET.SubElement(visual, "global", offwidth="1280", offheight="720")
    ET.SubElement(visual, "quality", shadowsize="4096")
    ET.SubElement(visual, "headlight", ambient="0.35 0.35 0.35", diffuse="0.4 0.4 0.4", specular="0.1 0.1 0.1")

    default = ET.SubElement(m, "default")
    for cls, attrs in (
            ("visual", dict(contype="0", conaffinity="0", group="1", mass="0")),
            ("wheel", dict(contype="1", conaffinity="0", group="3", condim="3", friction="1.0 0.005 0.0001",
                           rgba="0.1 0.1 0.1 0")),
            # priority 1: the caster's condim 1 (frictionless) wins over the floor's condim 3
            ("caster", dict(contype="1", conaffinity="0", group="3", condim="1", friction="0 0 0", priority="1",
                            rgba="0.5 0.5 0.5 0")),
            ("hand", dict(contype="2", conaffinity="0", group="3", condim="4", friction="1.0 0.02 0.001",
                          solref="0.01 1", rgba="0.8 0.7 0.6 0")),
            # self-contact geoms: they collide only through the explicit <pair>s below
            ("self", dict(contype="0", conaffinity="0", group="4", condim="3", friction="0.5 0.005 0.0001",
                          rgba="1 0.5 0.1 0.4")),
            ("support", dict(contype="1", conaffinity="1", condim="3", friction="0.8 0.005 0.0001"))):
        d = ET.SubElement(default, "default", attrib={"class": cls})
        ET.SubElement(d, "geom", **attrs)

    asset = ET.SubElement(m, "asset")
    ET.SubElement(asset, "texture", name="sky", type="skybox", builtin="gradient", rgb1="0.55 0.65 0.8",
                  rgb2="0.1 0.12 0.15", width="256", height="256")
    ET.SubElement(asset, "texture", name="grid", type="2d", builtin="checker", rgb1="0.32 0.34 0.36",
                  rgb2="0.26 0.28 0.3", width="512", height="512", mark="edge", markrgb="0.4 0.42 0.45")
    ET.SubElement(asset, "material", name="floor", texture="grid", texrepeat="8 8", reflectance="0.1")
    ET.SubElement(asset, "material", name="table", rgba="0.55 0.42 0.3 1")
    for name, rgba in materials.items():
        ET.SubElement(asset, "material", name=name, rgba=rgba)

    world = ET.SubElement(m, "worldbody")
    ET.SubElement(world, "light", name="key", pos="1.5 -1.5 3", dir="-0.45 0.45 -0.77", diffuse="0.6 0.6 0.6",
                  castshadow="true")
    ET.SubElement(world, "light", name="fill", pos="-1 1.5 2.5", dir="0.3 -0.45 -0.85", diffuse="0.3 0.3 0.3",
                  castshadow="false")
    ET.SubElement(world, "geom", name="floor", type="plane", size="6 6 0.1", material="floor",
                  attrib={"class": "support"})
    # the table: top 0.75 m high, front edge 0.40 m in front of the base origin
    table = ET.SubElement(world, "body", name="table", pos="0.70 0 0")
    ET.SubElement(table, "geom", name="table_top", type="box", size="0.30 0.50 0.02", pos="0 0 0.73",
                  material="table", attrib={"class": "support"})
    for i, (x, y) in enumerate(((0.27, 0.46), (0.27, -0.46), (-0.27, 0.46), (-0.27, -0.46))):
        ET.SubElement(table, "geom", name="table_leg%d" % i, type="box", size="0.02 0.02 0.355",
                      pos="%s %s 0.355" % (fmt(x), fmt(y)), material="table", contype="0", conaffinity="0")
    ET.SubElement(world, "camera", name="front", pos="2.3 0 1.45", xyaxes="0 1 0 -0.25 0 1", fovy="45")
    ET.SubElement(world, "camera", name="side", pos="0.45 -2.9 0.95", xyaxes="1 0 0 0 0.12 1", fovy="45")

    children = {}
    for j in joints:
        children.setdefault(j["parent"], []).append(j)
    actuated = [j for j in joints if j["type"] != "fixed" and j["mimic"] is None]

    proxies = self_collision_proxies(links)

    def add_geoms(body, link_name, link):
        for name, k, p0, p1, r in proxies:
            if name != link_name:
                continue
            attrs = {"name": "%s_self%d" % (name, k), "class": "self"}
            if p0 == p1:
                attrs.update(type="sphere", pos=fmt_exact_vec(p0), size=fmt_exact_vec([r]))
            else:
                attrs.update(type="capsule", fromto=fmt_exact_vec(p0 + p1), size=fmt_exact_vec([r]))
            ET.SubElement(body, "geom", attrib=attrs)
        for k, g in enumerate(link["visuals"]):
            attrs = geom_attrs(g, capsule=False)
            if g["material"]:
                attrs["material"] = g["material"]
            ET.SubElement(body, "geom", name="%s_visual%d" % (link_name, k), attrib=dict(attrs, **{"class": "visual"}))
        cls = contact_class(link_name)
        if cls is None:
            return
        for k, g in enumerate(link["collisions"]):
            # finger and hand cylinders collide as capsules of the same overall length (cheaper, smoother)
            attrs = geom_attrs(g, capsule=(cls == "hand"))
            if cls == "caster" and g["kind"] != "sphere":
                continue  # the base box itself touches nothing: only its caster spheres do
            ET.SubElement(body, "geom", name="%s_collision%d" % (link_name, k), attrib=dict(attrs, **{"class": cls}))

    def add_body(parent_el, joint, indent_name):
        link_name = joint["child"] if joint else "base_link"
        link = links[link_name]
        attrs = {"name": link_name}
        if joint:
            attrs["pos"] = fmt_vec(joint["xyz"])
            q = mat_to_quat(rpy_to_mat(joint["rpy"]))
            if abs(q[0] - 1) > 1e-12:
                attrs["quat"] = fmt_exact_vec(q)
        body = ET.SubElement(parent_el, "body", **attrs)
        if joint is None:
            ET.SubElement(body, "freejoint", name="base")
        inertial = link["inertial"]
        if inertial:
            q = mat_to_quat(rpy_to_mat(inertial["rpy"]))
            iattrs = dict(pos=fmt_vec(inertial["xyz"]), mass=fmt(inertial["mass"]),
                          fullinertia=fmt_vec(inertial["I"]))
            if abs(q[0] - 1) > 1e-12:
                iattrs["quat"] = fmt_exact_vec(q)
            ET.SubElement(body, "inertial", **iattrs)
        if joint:
            jattrs = dict(name=joint["name"], type="slide" if joint["type"] == "prismatic" else "hinge",
                          axis=fmt_vec(joint["axis"]), damping=fmt(joint["damping"]))
            if joint["friction"] > 0:
                jattrs["frictionloss"] = fmt(joint["friction"])
            if joint["type"] == "continuous":
                jattrs["limited"] = "false"
            else:
                jattrs.update(limited="true", range="%s %s" % (fmt(joint["lower"]), fmt(joint["upper"])))
            ET.SubElement(body, "joint", **jattrs)
        add_geoms(body, link_name, link)
        for child in children.get(link_name, []):
            if child["type"] == "fixed":
                add_frame(body, child)
            else:
                add_body(body, child, indent_name)

    def add_frame(body, joint):
        # a massless frame on a fixed joint: a site (and the camera for head_rgb)
        name = joint["child"]
        if links[name]["inertial"] or links[name]["visuals"] or children.get(name):
            raise ValueError("%s: fixed link %s must be a bare frame" % (urdf_path, name))
        q = mat_to_quat(rpy_to_mat(joint["rpy"]))
        ET.SubElement(body, "site", name=name, pos=fmt_vec(joint["xyz"]), quat=fmt_exact_vec(q), size="0.012",
                      rgba="1 0.2 0.2 0.6", group="2")
        if name == "head_rgb":
            # MuJoCo cameras look along their -z with y up: the frame's x axis is the optical axis
            ET.SubElement(body, "camera", name="head_rgb", pos=fmt_vec(joint["xyz"]), xyaxes="0 -1 0 0 0 1",
                          fovy="60")

    add_body(world, None, "")

    contact = ET.SubElement(m, "contact")
    for a, b in self_collision_pairs(proxies, joints):
        ET.SubElement(contact, "pair", geom1="%s_self%d" % proxies[a][:2], geom2="%s_self%d" % proxies[b][:2],
                      attrib={"class": "self"})

    equality = ET.SubElement(m, "equality")
    for j in joints:
        if j["mimic"]:
            src, mult, off = j["mimic"]
            # joint1 = polycoef[0] + polycoef[1] * joint2
            ET.SubElement(equality, "joint", name=j["name"], joint1=j["name"], joint2=src,
                          polycoef="%s %s 0 0 0" % (fmt(off), fmt(mult)))

    act = ET.SubElement(m, "actuator")
    for j in actuated:
        ET.SubElement(act, "motor", name=j["name"], joint=j["name"], gear="1", ctrllimited="true",
                      ctrlrange="%s %s" % (fmt(-j["effort"]), fmt(j["effort"])),
                      user="%s %s" % (fmt(j["velocity"]), fmt(TN_KNEE.get(j["name"], TN_KNEE_DEFAULT))))
    sensor = ET.SubElement(m, "sensor")
    for j in actuated:
        ET.SubElement(sensor, "jointpos", name=j["name"] + "_pos", joint=j["name"])
    for j in actuated:
        ET.SubElement(sensor, "jointvel", name=j["name"] + "_vel", joint=j["name"])
    for site in ("r_ee", "l_ee"):
        ET.SubElement(sensor, "framepos", name=site + "_pos", objtype="site", objname=site)
        ET.SubElement(sensor, "framequat", name=site + "_quat", objtype="site", objname=site)

    # the home keyframe: base on the floor, joints at the home pose (mimic joint follows its source)
    qpos = [0, 0, 0, 1, 0, 0, 0]
    for j in joints:
        if j["type"] == "fixed":
            continue
        if j["mimic"]:
            src, mult, off = j["mimic"]
            qpos.append(off + mult * home[src])
        else:
            qpos.append(home[j["name"]])
    keyframe = ET.SubElement(m, "keyframe")
    ET.SubElement(keyframe, "key", name="home", qpos=fmt_vec(qpos))
    write_xml(m, path)


def geom_attrs(g, capsule):
    attrs = {"pos": fmt_vec(g["xyz"])}
    q = mat_to_quat(rpy_to_mat(g["rpy"]))
    if abs(q[0] - 1) > 1e-12:
        attrs["quat"] = fmt_vec(q)
    if g["kind"] == "box":
        attrs.update(type="box", size=fmt_vec([s / 2 for s in g["size"]]))
    elif g["kind"] == "cylinder":
        r, length = g["size"]
        if capsule and length > 2 * r:
            attrs.update(type="capsule", size="%s %s" % (fmt(r), fmt(length / 2 - r)))
        else:
            attrs.update(type="cylinder", size="%s %s" % (fmt(r), fmt(length / 2)))
    else:
        attrs.update(type="sphere", size=fmt(g["size"][0]))
    return attrs


def doc_tables(urdf_path, home):
    """Markdown tables of the joints and link masses, for docs/robot.md (--doc-tables)."""
    _, links, joints = parse_urdf(urdf_path)
    out = ["| joint | type | parent -> child | axis | lower | upper | effort | velocity | damping | friction | home |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for j in joints:
        if j["type"] == "fixed":
            continue
        cont = j["type"] == "continuous"
        unit = "m" if j["type"] == "prismatic" else "rad"
        home_value = home.get(j["name"])
        note = "mimic of %s" % j["mimic"][0] if j["mimic"] else (fmt(home_value) if home_value is not None else "")
        out.append("| `%s` | %s | %s -> %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            j["name"], j["type"], j["parent"], j["child"], fmt_vec(j["axis"]),
            "-" if cont else fmt(j["lower"]) + " " + unit, "-" if cont else fmt(j["upper"]) + " " + unit,
            fmt(j["effort"]) + (" N" if unit == "m" else " N·m"), fmt(j["velocity"]) + " " + unit + "/s",
            fmt(j["damping"]), fmt(j["friction"]), note))
    out += ["", "| link | mass (kg) | COM in link frame (m) |", "|---|---|---|"]
    total = 0.0
    for name, link in links.items():
        if link["inertial"]:
            total += link["inertial"]["mass"]
            out.append("| %s | %s | %s |" % (name, fmt(link["inertial"]["mass"]), fmt_vec(link["inertial"]["xyz"])))
    out.append("| **total** | %s | |" % fmt(total))
    return "\n".join(out)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--out", default=os.path.dirname(here), help="output folder (default: models/)")
    parser.add_argument("--doc-tables", action="store_true", help="print the joint and mass tables of docs/robot.md")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    links, joints = build_robot()
    home = home_pose(joints)
    urdf = os.path.join(args.out, "duet.urdf")
    write_urdf(links, joints, urdf)
    write_home_yaml(home, os.path.join(args.out, "home_pose.yaml"))
    write_mjcf(urdf, home, os.path.join(args.out, "duet_scene.xml"))
    write_self_collision_yaml(os.path.join(args.out, "self_collision.yaml"))
    if args.doc_tables:
        print(doc_tables(urdf, home))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
