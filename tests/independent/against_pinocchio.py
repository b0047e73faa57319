#!/usr/bin/env python3
"""symdyn against an independent library: published robot URDFs (the example-robot-data collection, as their
vendors and maintainers wrote them) evaluated by `symdyn eval` and by Pinocchio, at seeded random states.

For each arm the chain runs from a base link to a tip link; joints off the chain are locked where symdyn locks them
(at 0 clamped into their limits) with Pinocchio's reduced model, and gravity is (0, 0, -9.81) in the base-link frame.
Compared: the inverse dynamics tau, the mass matrix H, the gravity torques D and C(q, qd) qd, rigid body only
(`--no-drives`), each as the largest error relative to the largest entry. Exit status 1 when any exceeds the tolerance.

Usage: tests/independent/against_pinocchio.py [path/to/symdyn]   (needs: pip install pin example-robot-data)
"""

import json
import os
import subprocess
import sys

import numpy as np
import pinocchio as pin

TOLERANCE = 1e-9
STATES = 10

# (file under example-robot-data's robots/, base link or None for the root, tip link or None for the only leaf)
ARMS = [
    ("ur_description/urdf/ur3_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur5_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur10_robot.urdf", None, "tool0"),
    ("panda_description/urdf/panda.urdf", None, "panda_hand_tcp"),
    ("kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector"),
    ("xarm_description/urdf/xarm7.urdf", None, None),
    ("z1_description/urdf/z1.urdf", None, None),
    ("so_arm_description/urdf/so100.urdf", None, None),
    ("so_arm_description/urdf/so101.urdf", None, "gripper_frame_link"),
    ("double_pendulum_description/urdf/double_pendulum.urdf", None, None),
    ("talos_data/robots/talos_left_arm.urdf", None, "gripper_left_fingertip_1_link"),
    ("talos_data/robots/talos_reduced.urdf", "base_link", "arm_left_7_link"),
    ("talos_data/robots/talos_reduced.urdf", "base_link", "leg_right_6_link"),
    ("baxter_description/urdf/baxter.urdf", "torso", "left_gripper"),
    ("tiago_description/robots/tiago.urdf", "base_footprint", "arm_tool_link"),
    ("g1_description/urdf/g1_29dof_rev_1_0.urdf", "pelvis", "left_ankle_roll_link"),
    ("g1_description/urdf/g1_29dof_rev_1_0.urdf", "pelvis", "left_wrist_yaw_link"),
]


def robots_dir():
    for base in sys.path:
        d = os.path.join(base, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("example-robot-data is not installed (pip install example-robot-data)")


def link_frame(model, name):
    fid = model.getFrameId(name, pin.BODY)
    if fid >= len(model.frames):
        raise ValueError(f"no link `{name}` in the Pinocchio model")
    return fid


def chain_model(path, base, tip):
    """The reduced Pinocchio model of the chain, the chain's joint names in order, and the lock configuration."""
    full = pin.buildModelFromUrdf(path)
    tip_frame = link_frame(full, tip) if tip else max(range(len(full.frames)), key=lambda f: full.frames[f].parentJoint)
    base_joint = full.frames[link_frame(full, base)].parentJoint if base else 0
    chain = []
    j = full.frames[tip_frame].parentJoint
    while j != base_joint and j != 0:
        chain.append(j)
        j = full.parents[j]
    chain.reverse()
    q_ref = pin.neutral(full)
    for k in range(1, full.njoints):
        jm = full.joints[k]
        if k in chain or jm.nq != 1:
            continue
        lo, hi = full.lowerPositionLimit[jm.idx_q], full.upperPositionLimit[jm.idx_q]
        q_ref[jm.idx_q] = min(max(0.0, lo), hi) if lo < hi else 0.0
    locked = [k for k in range(1, full.njoints) if k not in chain]
    reduced = pin.buildReducedModel(full, locked, q_ref)
    names = [full.names[k] for k in chain]
    # Gravity along -z of the base link.
    data = reduced.createData()
    pin.framesForwardKinematics(reduced, data, pin.neutral(reduced))
    rot = data.oMf[reduced.getFrameId(base, pin.BODY)].rotation if base else np.eye(3)
    reduced.gravity.linear = rot @ np.array([0.0, 0.0, -9.81])
    return reduced, names


def symdyn_eval(symdyn, path, base, tip, q, qd, qdd):
    args = [symdyn, "eval", path, "--no-drives", "--json"]
    args += ["--q=" + ",".join(map(repr, q)), "--qd=" + ",".join(map(repr, qd)), "--qdd=" + ",".join(map(repr, qdd))]
    if base:
        args += ["--base", base]
    if tip:
        args += ["--tip", tip]
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(run.stderr.strip())
    return json.loads(run.stdout)


def relative(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def check(symdyn, root, file, base, tip, rng):
    path = os.path.join(root, file)
    model, names = chain_model(path, base, tip)
    data = model.createData()
    joints = [model.joints[model.getJointId(n)] for n in names]
    worst = {"tau": 0.0, "H": 0.0, "D": 0.0, "Cqd": 0.0}
    for _ in range(STATES):
        q, qd, qdd = [], [], []
        qp, vp, ap = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv)
        for jm in joints:
            if jm.nq == 2:
                lo, hi = -np.pi, np.pi
            else:
                lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
                if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                    lo, hi = -np.pi, np.pi
            x, v, a = rng.uniform(lo, hi), rng.uniform(-1, 1), rng.uniform(-1, 1)
            q.append(x), qd.append(v), qdd.append(a)
            if jm.nq == 2:
                qp[jm.idx_q : jm.idx_q + 2] = [np.cos(x), np.sin(x)]
            else:
                qp[jm.idx_q] = x
            vp[jm.idx_v], ap[jm.idx_v] = v, a
        got = symdyn_eval(symdyn, path, base, tip, q, qd, qdd)
        idx = [jm.idx_v for jm in joints]
        tau = pin.rnea(model, data, qp, vp, ap)[idx]
        h = pin.crba(model, data, qp)
        h = np.triu(h) + np.triu(h, 1).T
        g = pin.computeGeneralizedGravity(model, data, qp)[idx]
        nle = pin.nonLinearEffects(model, data, qp, vp)[idx]
        worst["tau"] = max(worst["tau"], relative(got["tau"], tau))
        worst["H"] = max(worst["H"], relative(got["mass_matrix"], h[np.ix_(idx, idx)]))
        worst["D"] = max(worst["D"], relative(got["gravity"], g))
        worst["Cqd"] = max(worst["Cqd"], relative(got["coriolis"], nle - g))
    return len(names), worst


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    symdyn = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "target", "release", "symdyn")
    root = robots_dir()
    rng = np.random.default_rng(2026)
    failed = False
    print(f"{'robot (chain)':<58} {'dof':>3} {'tau':>9} {'H':>9} {'D':>9} {'C qd':>9}")
    for file, base, tip in ARMS:
        label = f"{file.split('/')[-1]} ({base or 'root'} -> {tip or 'leaf'})"
        try:
            dof, w = check(symdyn, root, file, base, tip, rng)
        except RuntimeError as e:
            print(f"{label:<58} symdyn failed: {e}")
            failed = True
            continue
        except (ValueError, IndexError) as e:
            # The reference itself cannot build this model (e.g. duplicate frame names): nothing to compare.
            print(f"{label:<58} skipped, Pinocchio cannot build the reduced model: {e}")
            continue
        bad = max(w.values()) > TOLERANCE
        failed |= bad
        mark = "  FAIL" if bad else ""
        print(f"{label:<58} {dof:>3} {w['tau']:>9.1e} {w['H']:>9.1e} {w['D']:>9.1e} {w['Cqd']:>9.1e}{mark}")
    print(f"largest error relative to the largest entry; tolerance {TOLERANCE:.0e}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
