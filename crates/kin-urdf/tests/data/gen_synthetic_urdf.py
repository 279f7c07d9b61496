#!/usr/bin/env python3
"""Synthetic URDF files that reproduce, with geometry anyone may ship, the two ways example-robot-data's
files used to be refused by kin. Usage: gen_synthetic_urdf.py OUT_DIR (writes the two files below).

textured_arm.urdf  a 6-joint arm (and a 2-joint side branch) whose visual materials and top-level
                   material hold an empty `<texture />`, as iCub's and Romeo's do (urdfdom accepts it,
                   urdf-rs does not); its links also carry visuals and collisions.
mimic_hand.urdf    a 3-joint arm with a hand of mimic joints: a finger whose middle and tip joints follow
                   its knuckle (master on the path; the tip is a mimic of a mimic, non-unit multipliers and
                   offsets), a second finger whose knuckle follows the first's (master off the path) with
                   a prismatic pad following a prismatic slider off the path, two joints following one
                   master with opposite signs (Talos's and TIAGo Pro's grippers), and a joint whose mimic
                   tag names no joint (as alex_psyonic_hands.urdf's do; it then moves on its own).
Origins and axes are drawn from a seeded generator: tilted, offset, not aligned with the parent frame.
"""
import os, sys
import numpy as np

rng = np.random.default_rng(2212)


def origin():
    xyz = rng.uniform(-0.2, 0.2, 3) + np.array([0, 0, 0.15])
    rpy = rng.uniform(-1.2, 1.2, 3)
    return 'xyz="%.6f %.6f %.6f" rpy="%.6f %.6f %.6f"' % (*xyz, *rpy)


def axis():
    a = rng.normal(size=3)
    a /= np.linalg.norm(a)
    return "%.6f %.6f %.6f" % tuple(a)


def link(name, textured=False):
    if not textured:
        return f'  <link name="{name}"/>\n'
    return f"""  <link name="{name}">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <geometry><mesh filename="package://nowhere/{name}.dae" scale="1 1 1"/></geometry>
      <material name="material.metal">
        <texture />
        <color rgba="0 0 0 1" />
      </material>
    </visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
"""


def joint(name, kind, parent, child, mimic=None):
    lim = ""
    if kind == "prismatic":
        lim = '<limit lower="-0.05" upper="0.08" effort="1" velocity="1"/>'
    elif kind == "revolute":
        lim = '<limit lower="-2.5" upper="2.0" effort="1" velocity="1"/>'
    mim = ""
    if mimic:
        master, k, c = mimic
        mim = f'<mimic joint="{master}"' + (f' multiplier="{k}"' if k is not None else "") + (
            f' offset="{c}"' if c is not None else "") + "/>"
    body = f'<parent link="{parent}"/><child link="{child}"/><origin {origin()}/>'
    if kind != "fixed":
        body += f'<axis xyz="{axis()}"/>{lim}{mim}'
    return f'  <joint name="{name}" type="{kind}">{body}</joint>\n'


def textured_arm():
    out = ['<?xml version="1.0"?>\n<robot name="textured_arm">\n',
           '  <material name="skin">\n    <texture />\n    <color rgba="1 1 1 1"/>\n  </material>\n']
    names = ["base"] + [f"l{i}" for i in range(1, 7)] + ["tool", "s1", "s2"]
    out += [link(n, textured=True) for n in names]
    kinds = ["revolute", "continuous", "revolute", "prismatic", "revolute", "continuous"]
    for i, k in enumerate(kinds, 1):
        out.append(joint(f"j{i}", k, names[i - 1], names[i]))
    out.append(joint("flange", "fixed", "l6", "tool"))
    out.append(joint("s1", "revolute", "l2", "s1"))
    out.append(joint("s2", "revolute", "s1", "s2"))
    out.append("</robot>\n")
    return "".join(out)


def mimic_hand():
    out = ['<?xml version="1.0"?>\n<robot name="mimic_hand">\n']
    links = ["base", "a1", "a2", "palm", "k1", "m1", "t1", "k2", "slider", "pad", "g1", "g2", "g3", "free1", "free2"]
    out += [link(n) for n in links]
    out.append(joint("arm1", "revolute", "base", "a1"))
    out.append(joint("arm2", "continuous", "a1", "a2"))
    out.append(joint("arm3", "revolute", "a2", "palm"))
    # Finger 1: the middle and tip follow the knuckle on the path (the tip via the middle).
    out.append(joint("knuckle1", "revolute", "palm", "k1"))
    out.append(joint("middle1", "revolute", "k1", "m1", mimic=("knuckle1", "-1.05851325", "0.72349796")))
    out.append(joint("tip1", "revolute", "m1", "t1", mimic=("middle1", "0.5", "-0.1")))
    # Finger 2: its knuckle follows finger 1's, off the path; its pad follows a slider off the path.
    out.append(joint("knuckle2", "revolute", "palm", "k2", mimic=("knuckle1", None, None)))
    out.append(joint("slider", "prismatic", "palm", "slider"))
    out.append(joint("pad2", "prismatic", "k2", "pad", mimic=("slider", "-1.0", "0.01")))
    # A gripper: two joints follow one master with opposite signs.
    out.append(joint("grip", "revolute", "palm", "g1"))
    out.append(joint("grip_a", "revolute", "g1", "g2", mimic=("grip", "1.0", "0.0")))
    out.append(joint("grip_b", "revolute", "g2", "g3", mimic=("grip", "-1.0", "0.0")))
    # A mimic tag naming no joint: ignored, the joint moves on its own.
    out.append(joint("free_a", "revolute", "palm", "free1", mimic=("no_such_joint", "2.0", "0.3")))
    out.append(joint("free_b", "revolute", "free1", "free2"))
    out.append("</robot>\n")
    return "".join(out)


out_dir = sys.argv[1]
os.makedirs(out_dir, exist_ok=True)
for name, text in [("textured_arm.urdf", textured_arm()), ("mimic_hand.urdf", mimic_hand())]:
    with open(os.path.join(out_dir, name), "w") as f:
        f.write(text)
