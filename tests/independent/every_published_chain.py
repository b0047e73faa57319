#!/usr/bin/env python3
"""Every chain of every published URDF: `symdyn gen --tip LEAF --stats --json` from the root link to each leaf link
of each URDF in the example-robot-data collection (arms, hands, quadrupeds, humanoids, drones, as their vendors and
maintainers wrote them: meshes, sensor frames, gazebo tags, rounding residues, mimic joints, zero inertias with
rounding noise).

Each chain must either generate its model (exit 0, one JSON object with the joint count and the operation counts)
and then evaluate it, or be refused with a clear error of a kind that describes the file, not the tool:
- the chain has no movable joint (a sensor or contact frame fixed to the root link);
- a link's inertia tensor has a negative principal moment beyond rounding (a physical error in the file);
- the file has several root links, or no links at all.
Anything else fails the check: another error, a panic, a crash, a timeout, output that is not one JSON object.

The evaluation, at one seeded random state per chain, drive terms included: `symdyn eval --json` (the numeric
spatial Newton-Euler recursion) against `symdyn eval --generated --json` (the generated functions on their
expression graph, the compiled code's values): the inverse dynamics, the mass matrix, the gravity torques,
`coriolis_matrix . qd` against the numeric C(q, qd) qd, the base regressor times the base parameters against the
inverse dynamics (at qrd = qd, qrdd = qdd), and the forward dynamics at the generated inverse dynamics' torques
against qdd (scored in torque space, H (qdd_gen - qdd), since the solve multiplies errors by H's condition number).
Each is scored by its largest error relative to the largest entry of its reference; above TOLERANCE it fails. A
chain with a joint that moves no inertia is only counted: its mass matrix is singular, and the generated evaluation
stops at the forward dynamics with an error that says so.

Prints how the time of `gen` grows with the number of joints (median and largest wall time and peak memory per
joint count) and the refusals by kind. Exit status 1 on any failure.

Usage: tests/independent/every_published_chain.py [path/to/symdyn]   (needs: pip install example-robot-data)
"""

import concurrent.futures
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

from published import robots_dir

# What a refusal may say: (kind, a phrase of the error message).
REFUSALS = [
    ("no movable joint on the chain", "has no movable joint"),
    ("negative principal moment in the file", "negative principal moment"),
    ("several root links", "has several root links"),
    ("no links", "the robot has no links"),
]
TIMEOUT_S = 300
TOLERANCE = 1e-9
# A chain with a joint that moves no inertia (placeholder links: mass 0, a zero tensor): H is singular, so the
# generated evaluation stops at the forward dynamics, with an error that says so; its load warned about it.
NO_INERTIA = "a joint moves no inertia (forward dynamics undefined, not compared)"


def chains_of(path, seen):
    """The distinct chains of a URDF: `(leaves, tips)` with `leaves` the number of leaf links (links that are no
    joint's parent) and `tips` one leaf per chain not in `seen` (which it extends). A chain is the joints from the
    root to the leaf with their types, origins and axes and the inertial data of the links they carry, up to the
    last movable joint: leaves past it differ only in fixed frames (sensor and contact frames on one link), and the
    variants of a robot in several files (collision boxes or meshes) share their chains. `(0, [])` when the file
    does not parse."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        return 0, []
    links = {l.get("name"): l for l in root.findall("link")}
    joint_to = {}
    for j in root.findall("joint"):
        parent, child = j.find("parent"), j.find("child")
        if parent is not None and child is not None:
            joint_to[child.get("link")] = (parent.get("link"), j)
    parents = {p for p, _ in joint_to.values()}
    leaves = [l for l in links if l not in parents]

    def text(element):
        return "" if element is None else ET.tostring(element, encoding="unicode").strip()

    tips = []
    for leaf in leaves:
        steps = []
        link = leaf
        while link in joint_to and len(steps) <= len(links):
            parent, j = joint_to[link]
            inertial = links[link].find("inertial") if link in links else None
            steps.append((j.get("type"), text(j.find("origin")), text(j.find("axis")), text(inertial)))
            link = parent
        steps.reverse()
        movable = [k for k, step in enumerate(steps) if step[0] != "fixed"]
        key = tuple(steps[: movable[-1] + 1]) if movable else ("no movable joint", path)
        if key not in seen:
            seen.add(key)
            tips.append(leaf)
    return len(leaves), tips


def call(args):
    """(exit status, stdout, stderr, seconds, peak KiB) of one command, or None after TIMEOUT_S."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.monotonic()
        p = subprocess.Popen(args, stdout=out, stderr=err, text=True)
        # wait4 gives this child's own peak resident memory.
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() - start > TIMEOUT_S:
                p.kill()
                os.wait4(p.pid, 0)
                return None
            time.sleep(0.002)
        seconds = time.monotonic() - start
        out.seek(0)
        err.seek(0)
        return os.waitstatus_to_exitcode(status), out.read(), err.read(), seconds, usage.ru_maxrss


def run(symdyn, path, tip):
    """(verdict, detail, seconds, peak KiB) of one `gen` call; verdict is "ok" (detail: the joint count), a refusal
    kind, or "FAIL"."""
    result = call([symdyn, "gen", path, "--stats", "--json"] + (["--tip", tip] if tip else []))
    if result is None:
        return "FAIL", "timeout after %d s" % TIMEOUT_S, TIMEOUT_S, 0
    returncode, stdout, stderr, seconds, peak = result
    errors = [l for l in stderr.splitlines() if not l.startswith("warning:")]
    if "panicked" in stderr:
        return "FAIL", "panic: " + stderr.strip()[-400:], seconds, peak
    if returncode == 0:
        try:
            stats = json.loads(stdout)
        except json.JSONDecodeError as e:
            return "FAIL", "output is not one JSON object: %s" % e, seconds, peak
        if not isinstance(stats.get("dof"), int) or "inverse_dynamics" not in stats.get("functions", {}):
            return "FAIL", "JSON without dof or functions: %s" % stdout[:200], seconds, peak
        return "ok", stats["dof"], seconds, peak
    if returncode != 1:
        return "FAIL", "exit status %s: %s" % (returncode, stderr.strip()[-400:]), seconds, peak
    message = " ".join(errors)
    for kind, phrase in REFUSALS:
        if phrase in message:
            return kind, message, seconds, peak
    return "FAIL", "unexpected error: " + message[:400], seconds, peak


def relative(got, want):
    """Largest |got - want| relative to the largest |want| (or absolute when want is all zero)."""
    g, w = _flat(got), _flat(want)
    if len(g) != len(w):
        return float("inf")
    scale = max([abs(x) for x in w] + [0.0]) or 1.0
    return max([abs(a - b) for a, b in zip(g, w)] + [0.0]) / scale


def _flat(v):
    return [x for e in v for x in _flat(e)] if isinstance(v, list) else [float(v)]


def evaluate(symdyn, path, tip, dof, seed):
    """The largest relative error of each generated function against the numeric recursion at one random state:
    a dict, or a string saying what went wrong."""
    rng = random.Random(seed)
    state = {k: [rng.uniform(-1.0, 1.0) * scale for _ in range(dof)] for k, scale in
             (("q", 1.0), ("qd", 1.0), ("qdd", 2.0))}
    args = [symdyn, "eval", path, "--json"] + (["--tip", tip] if tip else [])
    args += ["--%s=%s" % (k, ",".join(repr(x) for x in v)) for k, v in state.items()]
    outs = []
    for extra in ([], ["--generated"]):
        result = call(args + extra)
        if result is None:
            return "eval%s: timeout after %d s" % (" --generated" if extra else "", TIMEOUT_S)
        returncode, stdout, stderr, _, _ = result
        if returncode == 1 and extra and "the joint moves no inertia" in stderr:
            return NO_INERTIA
        if returncode != 0:
            return "eval%s: exit %s: %s" % (" --generated" if extra else "", returncode, stderr.strip()[-400:])
        try:
            outs.append(json.loads(stdout))
        except json.JSONDecodeError as e:
            return "eval: output is not one JSON object: %s" % e
    numeric, generated = outs
    f = generated["functions"]
    qd, qdd = state["qd"], state["qdd"]
    c_qd = [sum(c * v for c, v in zip(row, qd)) for row in f["coriolis_matrix"]]
    y_beta = [sum(y * b for y, b in zip(row, f["base_parameters"])) for row in f["slotine_li_regressor"]]
    h = f["mass_matrix"]
    dqdd = [a - b for a, b in zip(f["forward_dynamics"], qdd)]
    h_dqdd = [sum(x * y for x, y in zip(row, dqdd)) for row in h]
    tau = numeric["tau"]
    scale = max(abs(x) for x in tau) or 1.0
    return {
        "tau": relative(f["inverse_dynamics"], tau),
        "H": relative(h, numeric["mass_matrix"]),
        "D": relative(f["gravity_torques"], numeric["gravity"]),
        "C qd": relative(c_qd, numeric["coriolis"]),
        "Y beta": relative(y_beta, tau),
        "FD": max([abs(x) for x in h_dqdd] + [0.0]) / scale,
    }


def main():
    symdyn = sys.argv[1] if len(sys.argv) > 1 else "target/debug/symdyn"
    base = robots_dir()
    files = sorted(os.path.join(d, f) for d, _, fs in os.walk(base) for f in fs if f.endswith(".urdf"))
    by_dof = {}
    refusals = {}
    failures = []
    seen = set()
    jobs = []
    for path in files:
        name = os.path.relpath(path, base)
        leaves, tips = chains_of(path, seen)
        # One leaf: the default tip; none (no links, or unparsable): the file as it is.
        for tip in (tips if leaves > 1 else [None]):
            jobs.append((path, tip, "%s --tip %s" % (name, tip) if tip else name))
    chains = len(jobs)
    # One `gen` per core at a time (times are each call's own wall time).
    def job(k):
        path, tip, _ = jobs[k]
        verdict, detail, seconds, peak = run(symdyn, path, tip)
        errors = evaluate(symdyn, path, tip, detail, seed=k) if verdict == "ok" else None
        return verdict, detail, seconds, peak, errors

    worst = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        results = pool.map(job, range(len(jobs)))
        for (_, _, where), (verdict, detail, seconds, peak, errors) in zip(jobs, results):
            if verdict == "ok":
                by_dof.setdefault(detail, []).append((seconds, peak, where))
                if errors == NO_INERTIA:
                    refusals.setdefault(NO_INERTIA, []).append(where)
                    continue
                if isinstance(errors, str):
                    failures.append((where, errors))
                    continue
                for quantity, e in errors.items():
                    if quantity not in worst or e > worst[quantity][0]:
                        worst[quantity] = (e, where)
                    if not e <= TOLERANCE:
                        failures.append((where, "%s differs by %.1e relative (tolerance %.0e)" % (quantity, e,
                                                                                                  TOLERANCE)))
            elif verdict == "FAIL":
                failures.append((where, detail))
            else:
                refusals.setdefault(verdict, []).append(where)
    generated = sum(len(v) for v in by_dof.values())
    not_compared = len(refusals.get(NO_INERTIA, []))
    refused = sum(len(v) for k, v in refusals.items() if k != NO_INERTIA)
    print("%d URDF files, %d chains: %d generated (%d of them compared with the numeric recursion, %d with a joint "
          "that moves no inertia), %d refused; %d failed" %
          (len(files), chains, generated, generated - not_compared, not_compared, refused, len(failures)))
    print("\n| joints | chains | median time | largest time | largest peak memory | slowest |")
    print("|---|---|---|---|---|---|")
    for dof in sorted(by_dof):
        runs = by_dof[dof]
        slowest = max(runs)
        print("| %d | %d | %.2f s | %.2f s | %.0f MiB | %s |" % (
            dof, len(runs), statistics.median(r[0] for r in runs), slowest[0], max(r[1] for r in runs) / 1024,
            slowest[2]))
    print("\ngenerated functions against the numeric recursion, largest relative error over the chains:")
    for quantity, (e, where) in worst.items():
        print("  %-7s %.1e  (%s)" % (quantity, e, where))
    print("\nrefused or not compared (a property of the file):")
    for kind, where in sorted(refusals.items()):
        files_refused = sorted({w.split(" --tip ")[0] for w in where})
        shown = ", ".join(files_refused[:6]) + (", ..." if len(files_refused) > 6 else "")
        print("  %s: %d chains in %d files (%s)" % (kind, len(where), len(files_refused), shown))
    if failures:
        print("\nFAILED:")
        for where, detail in failures:
            print("  %s: %s" % (where, detail))
        sys.exit(1)


if __name__ == "__main__":
    main()
