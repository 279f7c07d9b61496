#!/usr/bin/env python3
"""Pinocchio's kinematics of every serial root-to-leaf path of some URDF files, for kin's URDF tests.

Usage: gen_path_reference.py OUT.json SEED SAMPLES URDF_DIR FILE...

The paths: for every FILE (relative to URDF_DIR), every leaf link (a link that is no joint's parent)
whose path from the root link crosses 2 to 12 movable joints (revolute, continuous, prismatic; mimic
joints count). That is 520 paths over the 69 URDF files of example-robot-data 6.0.0.

The coordinates of a path are its movable joints in order from the root, except that a mimic joint
stands for the joint it mimics (followed through mimics of mimics), and each coordinate is listed once,
where it first appears: the masters only, as Pinocchio's `buildModelFromUrdf(path, mimic=True)` makes
them. A master may lie off the path (the Panda's second finger follows the first).

For each path, SAMPLES random configurations (each coordinate within its limits; continuous joints and
unbounded ones in [-pi, pi]; every other joint of the model at its neutral value) give:
  q  the coordinates' values (URDF convention: its zero, its sign, metres for prismatic joints)
  T  the leaf link's pose in the root link's frame, 16 numbers row-major
  J  6 x n geometric Jacobian of the leaf link's origin in the root link's frame, rows (vx vy vz wx wy wz),
     one column per coordinate: Pinocchio's, checked here against central differences of its FK.
Pinocchio 4.1's mimic support refuses a file whose mimic joint it meets before its master (a master in
another branch, or none: "The parent joint of the mimic joint is not in the kinematic tree"); such a file is loaded without
mimic support (every joint independent) and the mimic joints are set here, `q = multiplier * q_master +
offset`, their Jacobian columns added into the master's times the multiplier: the file's entry says
`"mimic": "generator"`. Files Pinocchio cannot load at all are listed under "refused" with its message.
"""
import json, math, os, sys
import xml.etree.ElementTree as ET
import numpy as np
import pinocchio as pin

MOVABLE = ("revolute", "continuous", "prismatic")


def mimics_of(file):
    """Every mimic joint's (root master, multiplier, offset), mimics of mimics composed."""
    direct = {}
    for j in ET.parse(file).getroot().findall("joint"):
        m = j.find("mimic")
        if m is not None:
            direct[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1)), float(m.get("offset", 0)))
    names = {j.get("name") for j in ET.parse(file).getroot().findall("joint")}
    # A mimic of no joint is ignored: the joint moves on its own (as urdfdom reads it, and kin).
    direct = {k: v for k, v in direct.items() if v[0] in names}
    out = {}
    for name, (master, k, c) in direct.items():
        seen = {name}
        while master in direct:
            assert master not in seen, f"{file}: mimic loop at {master}"
            seen.add(master)
            m2, k2, c2 = direct[master]
            master, k, c = m2, k * k2, k * c2 + c
        out[name] = (master, k, c)
    return out


def paths_of(file):
    """(root, leaf, coordinate names, movable joint count) for every path with 2 to 12 movable joints."""
    robot = ET.parse(file).getroot()
    links = [l.get("name") for l in robot.findall("link")]
    joints = {}
    parent_of = {}
    for j in robot.findall("joint"):
        mimic = j.find("mimic")
        joints[j.get("name")] = (j.get("type"), None if mimic is None else mimic.get("joint"))
        parent_of[j.find("child").get("link")] = (j.find("parent").get("link"), j.get("name"))
    # A mimic of no joint is ignored: the joint moves on its own (as urdfdom reads it, and kin).
    joints = {k: (t, m if m in joints else None) for k, (t, m) in joints.items()}
    parents = {p for p, _ in parent_of.values()}
    out = []
    for leaf in (l for l in links if l not in parents):
        steps, link = [], leaf
        while link in parent_of:
            link, joint = parent_of[link]
            steps.append(joint)
        steps.reverse()
        movable = [j for j in steps if joints[j][0] in MOVABLE]
        if not 2 <= len(movable) <= 12:
            continue
        coords = []
        for j in movable:
            seen = {j}
            while joints[j][1] is not None:
                j = joints[j][1]
                assert j not in seen, f"{file}: mimic loop at {j}"
                seen.add(j)
            assert joints[j][0] in MOVABLE, f"{file}: {j} is mimicked but not movable"
            if j not in coords:
                coords.append(j)
        out.append((link, leaf, coords, len(movable)))
    return out


def relative(model, data, fb, ft):
    """The leaf's pose and Jacobian (all nv columns) relative to the root frame, in the root's axes."""
    Tb, Tt = data.oMf[fb], data.oMf[ft]
    Jb = pin.getFrameJacobian(model, data, fb, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    Jt = pin.getFrameJacobian(model, data, ft, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    R = Tb.rotation
    r = Tt.translation - Tb.translation
    v = Jt[:3] - Jb[:3] - np.cross(Jb[3:].T, r).T
    w = Jt[3:] - Jb[3:]
    return (Tb.inverse() * Tt).homogeneous, np.vstack([R.T @ v, R.T @ w])


def main():
    out_file, seed, n, urdf_dir = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    result = {"generator": "gen_path_reference.py", "pinocchio": pin.__version__, "files": []}
    for rel in sys.argv[5:]:
        path = os.path.join(urdf_dir, rel)
        entry = {"urdf": rel, "paths": []}
        result["files"].append(entry)
        mimics = {}
        try:
            model = pin.buildModelFromUrdf(path, mimic=True)
        except Exception as e:  # noqa: BLE001 - record why Pinocchio refuses the file
            try:
                model = pin.buildModelFromUrdf(path)
            except Exception as e:  # noqa: BLE001
                entry["refused"] = str(e)
                continue
            entry["mimic"] = "generator"
            mimics = mimics_of(path)
        # The mimic joints the generator sets: (idx_q, idx_v, master's name, multiplier, offset).
        followers = []
        for name, (master, k, c) in mimics.items():
            jm = model.joints[model.getJointId(name)]
            assert jm.nq == 1, f"{rel}: mimic joint {name} is continuous"
            followers.append((jm.idx_q, jm.idx_v, master, k, c))
        data = model.createData()
        rng = np.random.default_rng(seed + sum(map(ord, rel)))
        for root, leaf, coords, movable in paths_of(path):
            fb = model.getFrameId(root, pin.FrameType.BODY)
            ft = model.getFrameId(leaf, pin.FrameType.BODY)
            info = []
            for name in coords:
                jm = model.joints[model.getJointId(name)]
                continuous = jm.nq == 2
                lo, hi = float(model.lowerPositionLimit[jm.idx_q]), float(model.upperPositionLimit[jm.idx_q])
                if continuous or not (math.isfinite(lo) and math.isfinite(hi)):
                    lo, hi = -math.pi, math.pi
                info.append(dict(name=name, continuous=continuous, idx_q=jm.idx_q, idx_v=jm.idx_v, lo=lo, hi=hi))
            samples = []
            for _ in range(n):
                x = [float(rng.uniform(c["lo"], c["hi"])) for c in info]

                def config(x):
                    q = pin.neutral(model)
                    for c, v in zip(info, x):
                        if c["continuous"]:
                            q[c["idx_q"]], q[c["idx_q"] + 1] = math.cos(v), math.sin(v)
                        else:
                            q[c["idx_q"]] = v
                    for iq, _, master, k, c in followers:
                        mq = model.joints[model.getJointId(master)]
                        assert mq.nq == 1, f"{rel}: mimicked joint {master} is continuous"
                        q[iq] = k * q[mq.idx_q] + c
                    return q

                def fk(x):
                    pin.forwardKinematics(model, data, config(x))
                    pin.updateFramePlacements(model, data)
                    return (data.oMf[fb].inverse() * data.oMf[ft])

                q = config(x)
                pin.computeJointJacobians(model, data, q)
                pin.updateFramePlacements(model, data)
                T, J = relative(model, data, fb, ft)
                for _, iv, master, k, _ in followers:
                    J[:, model.joints[model.getJointId(master)].idx_v] += k * J[:, iv]
                J = J[:, [c["idx_v"] for c in info]]
                # Central differences of the FK, as an independent check of the mimic columns.
                h = 1e-6
                for k in range(len(x)):
                    xp, xm = list(x), list(x)
                    xp[k] += h
                    xm[k] -= h
                    Tp, Tm = fk(xp), fk(xm)
                    dv = (Tp.translation - Tm.translation) / (2 * h)
                    dw = pin.log3(Tp.rotation @ Tm.rotation.T) / (2 * h)
                    fd = np.concatenate([dv, dw])
                    assert np.abs(fd - J[:, k]).max() < 1e-5, (rel, leaf, coords[k], fd, J[:, k])
                samples.append({"q": x, "T": [float(v) for v in T.reshape(-1)], "J": J.tolist()})
            entry["paths"].append(
                {"base": root, "tip": leaf, "movable": movable, "coordinates": coords, "samples": samples}
            )
    # One path a line, so that a regenerated file diffs path by path.
    with open(out_file, "w") as f:
        head = {k: v for k, v in result.items() if k != "files"}
        f.write(json.dumps(head, separators=(",", ":"))[:-1] + ',"files":[\n')
        for i, entry in enumerate(result["files"]):
            rest = {k: v for k, v in entry.items() if k != "paths"}
            f.write(json.dumps(rest, separators=(",", ":"))[:-1] + ',"paths":[\n')
            f.write(",\n".join(json.dumps(p, separators=(",", ":")) for p in entry["paths"]))
            f.write("\n]}" + ("," if i + 1 < len(result["files"]) else "") + "\n")
        f.write("]}\n")
    print(sum(len(e["paths"]) for e in result["files"]), "paths;", sum("refused" in e for e in result["files"]), "files refused")


if __name__ == "__main__":
    main()
