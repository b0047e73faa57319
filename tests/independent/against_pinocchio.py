#!/usr/bin/env python3
"""symdyn against an independent library: published robot URDFs (the example-robot-data collection, as their
vendors and maintainers wrote them) evaluated by symdyn and by Pinocchio, at seeded random states.

For each arm the chain runs from a base link to a tip link; joints off the chain are locked where symdyn locks them
(at 0 clamped into their limits) with Pinocchio's reduced model, and gravity is (0, 0, -9.81) in the base-link frame.
Everything is rigid body only (`--no-drives`) and each quantity is scored by its largest error relative to its
largest entry, the worst over the states. Exit status 1 when any exceeds its tolerance.

Two symdyn evaluations at each state:
- `symdyn eval --json`, the numeric recursions: the inverse dynamics tau (against pin.rnea), the mass matrix H
  (pin.crba), the gravity torques D (pin.computeGeneralizedGravity) and C(q, qd) qd (pin.nonLinearEffects - D);
- `symdyn eval --generated --json`, every generated function evaluated on its expression graph (the values of the
  emitted Rust): inverse_dynamics, mass_matrix, gravity_torques and coriolis_matrix . qd as above, and the matrix
  coriolis_matrix itself (pin.computeCoriolisMatrix: both are the Christoffel-consistent C); forward_dynamics
  (pin.aba at the same tau, the generated inverse dynamics at the state; scored in torque space, H (qdd - qdd_pin)
  relative to the largest entry of tau, since solving with H multiplies the models' differences by its condition
  number); tip_pose (data.oMf of the tip link frame,
  relative to the base link frame); tip_jacobian (pin.computeFrameJacobian, LOCAL_WORLD_ALIGNED, rotated into the
  base-link frame; rows linear then angular); tip_jacobian_dot_qd (pin.getFrameClassicalAcceleration at qdd = 0,
  LOCAL_WORLD_ALIGNED, rotated likewise); inverse_dynamics_derivatives (pin.computeRNEADerivatives: dtau/dq,
  dtau/dqd) and forward_dynamics_derivatives (pin.computeABADerivatives: dqdd/dq, dqdd/dqd and Minv, each scored
  as H times it, like the forward dynamics).
The tip is the --tip link frame (links after the last movable joint merged, their fixed origins composed into the
tool transform), or the only leaf link.

Usage: tests/independent/against_pinocchio.py [path/to/symdyn]   (needs: pip install pin example-robot-data)
"""

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

from published import robots_dir

TOLERANCE = 1e-9
# The derivatives (forward mode through the Newton-Euler graph, against Pinocchio's analytic recursions).
TOLERANCE_DERIVATIVES = 1e-8
STATES = 10
# Of the STATES, how many also evaluate the generated functions (each call builds the expression graph).
GENERATED_STATES = 10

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


def link_frame(model, name):
    fid = model.getFrameId(name, pin.BODY)
    if fid >= len(model.frames):
        raise ValueError(f"no link `{name}` in the Pinocchio model")
    return fid


def leaf_link(path):
    """The only leaf link of the URDF tree (symdyn's default tip)."""
    root = ET.parse(path).getroot()
    parents = {j.find("parent").get("link") for j in root.findall("joint")}
    leaves = [link.get("name") for link in root.findall("link") if link.get("name") not in parents]
    if len(leaves) != 1:
        raise ValueError(f"the tree has {len(leaves)} leaves: no default tip")
    return leaves[0]


def chain_model(path, base, tip):
    """The reduced Pinocchio model of the chain, the chain's joint names in order, and the frame ids of the base
    link (None for the root) and of the tip link in the reduced model."""
    full = pin.buildModelFromUrdf(path)
    tip = tip or leaf_link(path)
    tip_frame = link_frame(full, tip)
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
    base_frame = link_frame(reduced, base) if base else None
    # Gravity along -z of the base link.
    data = reduced.createData()
    pin.framesForwardKinematics(reduced, data, pin.neutral(reduced))
    rot = data.oMf[base_frame].rotation if base else np.eye(3)
    reduced.gravity.linear = rot @ np.array([0.0, 0.0, -9.81])
    return reduced, names, base_frame, link_frame(reduced, tip)


def symdyn_eval(symdyn, path, base, tip, q, qd, qdd, generated=False):
    args = [symdyn, "eval", path, "--no-drives", "--json"] + (["--generated"] if generated else [])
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


def symmetric(upper):
    """The full matrix of one whose upper triangle Pinocchio fills (crba, Minv)."""
    return np.triu(upper) + np.triu(upper, 1).T


# The columns of the table: the numeric `symdyn eval`, then the generated functions.
NUMERIC = ["tau", "H", "D", "Cqd"]
GENERATED = ["tau", "H", "D", "Cqd", "C", "FD", "pose", "J", "Jdqd", "dID", "dFD"]
DERIVATIVES = {"dID", "dFD"}


def generated_errors(got, model, data, qp, vp, idx, base_frame, tip_frame):
    """The generated functions at one state against Pinocchio: the relative error of each GENERATED column."""
    f = got["functions"]
    ix = np.ix_(idx, idx)
    tau_in = np.zeros(model.nv)
    tau_in[idx] = got["inputs"]["tau"]
    g = pin.computeGeneralizedGravity(model, data, qp)[idx]
    nle = pin.nonLinearEffects(model, data, qp, vp)[idx]
    qd = np.asarray(got["inputs"]["qd"])
    qdd = np.zeros(model.nv)
    qdd[idx] = got["inputs"]["qdd"]
    e = {
        "tau": relative(f["inverse_dynamics"], pin.rnea(model, data, qp, vp, qdd)[idx]),
        "H": relative(f["mass_matrix"], symmetric(pin.crba(model, data, qp))[ix]),
        "D": relative(f["gravity_torques"], g),
        "Cqd": relative(np.asarray(f["coriolis_matrix"]) @ qd, nle - g),
        "C": relative(f["coriolis_matrix"], pin.computeCoriolisMatrix(model, data, qp, vp)[ix]),
    }
    # Solving with H multiplies the two models' differences by its condition number (a plain relative error of qdd
    # of 5e-8 at cond(H) = 3000 on the Kinova, where tau differs by 3e-12): what solves with H is scored in torque
    # space with Pinocchio's H, the forward dynamics as H (qdd - qdd_pin) relative to the largest entry of tau, the
    # derivatives as H x against H x_pin.
    h = symmetric(pin.crba(model, data, qp))[ix]
    residual = h @ (np.asarray(f["forward_dynamics"]) - pin.aba(model, data, qp, vp, tau_in)[idx])
    e["FD"] = float(np.max(np.abs(residual)) / max(np.max(np.abs(tau_in)), 1e-300))
    # Kinematics of the tip, in the base-link frame.
    pin.forwardKinematics(model, data, qp, vp, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    base = data.oMf[base_frame] if base_frame is not None else pin.SE3.Identity()
    r = base.rotation.T
    e["pose"] = relative(f["tip_pose"], base.actInv(data.oMf[tip_frame]).homogeneous)
    acc = pin.getFrameClassicalAcceleration(model, data, tip_frame, pin.LOCAL_WORLD_ALIGNED)
    e["Jdqd"] = relative(f["tip_jacobian_dot_qd"], np.concatenate([r @ acc.linear, r @ acc.angular]))
    jac = pin.computeFrameJacobian(model, data, qp, tip_frame, pin.LOCAL_WORLD_ALIGNED)[:, idx]
    e["J"] = relative(f["tip_jacobian"], np.vstack([r @ jac[:3], r @ jac[3:]]))
    # Derivatives.
    dtau_dq, dtau_dv, _ = pin.computeRNEADerivatives(model, data, qp, vp, qdd)
    want = np.concatenate([dtau_dq[ix].ravel(), dtau_dv[ix].ravel()])
    e["dID"] = relative(np.ravel(f["inverse_dynamics_derivatives"]), want)
    ddq_dq, ddq_dv, minv = pin.computeABADerivatives(model, data, qp, vp, tau_in)
    want = [ddq_dq[ix], ddq_dv[ix], symmetric(minv)[ix]]
    e["dFD"] = relative([h @ np.asarray(m) for m in f["forward_dynamics_derivatives"]], [h @ m for m in want])
    return e


def check(symdyn, root, file, base, tip, rng):
    path = os.path.join(root, file)
    model, names, base_frame, tip_frame = chain_model(path, base, tip)
    data = model.createData()
    joints = [model.joints[model.getJointId(n)] for n in names]
    idx = [jm.idx_v for jm in joints]
    numeric = dict.fromkeys(NUMERIC, 0.0)
    generated = dict.fromkeys(GENERATED, 0.0)
    for k in range(STATES):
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
        tau = pin.rnea(model, data, qp, vp, ap)[idx]
        h = symmetric(pin.crba(model, data, qp))
        g = pin.computeGeneralizedGravity(model, data, qp)[idx]
        nle = pin.nonLinearEffects(model, data, qp, vp)[idx]
        numeric["tau"] = max(numeric["tau"], relative(got["tau"], tau))
        numeric["H"] = max(numeric["H"], relative(got["mass_matrix"], h[np.ix_(idx, idx)]))
        numeric["D"] = max(numeric["D"], relative(got["gravity"], g))
        numeric["Cqd"] = max(numeric["Cqd"], relative(got["coriolis"], nle - g))
        if k < GENERATED_STATES:
            got = symdyn_eval(symdyn, path, base, tip, q, qd, qdd, generated=True)
            for key, err in generated_errors(got, model, data, qp, vp, idx, base_frame, tip_frame).items():
                generated[key] = max(generated[key], err)
    return len(names), numeric, generated


def failing(numeric, generated):
    """Whether any column exceeds its tolerance."""
    worst = max(numeric.values())
    worst_generated = max(v for k, v in generated.items() if k not in DERIVATIVES)
    worst_derivative = max(generated[k] for k in DERIVATIVES)
    return worst > TOLERANCE or worst_generated > TOLERANCE or worst_derivative > TOLERANCE_DERIVATIVES


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    symdyn = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "target", "debug", "symdyn")
    root = robots_dir()
    rng = np.random.default_rng(2026)
    failed = False
    width = 54
    print(f"{'':<{width}} {'':>3} {'symdyn eval':<31} {'symdyn eval --generated'}")
    columns = " ".join(f"{c:>7}" for c in NUMERIC) + " | " + " ".join(f"{c:>7}" for c in GENERATED)
    print(f"{'robot (chain)':<{width}} {'dof':>3} {columns}")
    for file, base, tip in ARMS:
        label = f"{file.split('/')[-1].removesuffix('.urdf')} ({base or 'root'} -> {tip or 'leaf'})"
        try:
            dof, numeric, generated = check(symdyn, root, file, base, tip, rng)
        except RuntimeError as e:
            print(f"{label:<{width}} symdyn failed: {e}")
            failed = True
            continue
        except (ValueError, IndexError) as e:
            # The reference itself cannot build this model (e.g. duplicate frame names): nothing to compare.
            print(f"{label:<{width}} skipped, Pinocchio cannot build the reduced model: {e}")
            continue
        bad = failing(numeric, generated)
        failed |= bad
        mark = "  FAIL" if bad else ""
        values = " ".join(f"{numeric[c]:>7.0e}" for c in NUMERIC) + " | "
        values += " ".join(f"{generated[c]:>7.0e}" for c in GENERATED)
        print(f"{label:<{width}} {dof:>3} {values}{mark}")
    print(
        f"largest error relative to the largest entry over {STATES} states ({GENERATED_STATES} for the generated "
        f"functions; FD and dFD in torque space); tolerance {TOLERANCE:.0e}, {TOLERANCE_DERIVATIVES:.0e} for dID, dFD"
    )
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
