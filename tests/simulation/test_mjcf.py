"""MuJoCo checks of `softbot compile --format mjcf` (docs/simulation.md), run by
tests/simulation/run.sh: every MJCF loads and steps without warnings; its mass, centre of mass
and inertia (MuJoCo's own computations) equal report.json's to 1e-9; static loads by
simulation give the body's axial and bending stiffness within 1 % and the closed-form gravity
sag of the chain; the example schedule crawls forward, the same on every run; bad schedules
are clear errors.

    python3 tests/simulation/test_mjcf.py SOFTBOT_BINARY
"""

import json
import os
import subprocess
import sys
import tempfile

import mujoco
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "simulate", "softbot_simulate.py")
SCHEDULE = os.path.join(ROOT, "simulate", "caterpillar_crawl.json")
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)


def rel(a, b):
    return abs(a - b) / abs(b)


# softbot (x, y, z) -> MuJoCo (x, -z, y): MuJoCo vector v is R @ softbot vector.
R = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])


def compile_spec(binary, spec, out):
    r = subprocess.run([binary, "compile", os.path.join(ROOT, "specs", spec), "-o", out, "--format", "json,mjcf"],
                       capture_output=True, text=True)
    if r.returncode not in (0, 3):  # 3: targets not met; the design is still written
        sys.exit(f"softbot compile {spec} failed ({r.returncode}):\n{r.stderr}")
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def fixed(path, gravity=(0, 0, 0), contacts=False):
    """The model with its first half welded to the world (no freejoint), for static loads."""
    with open(path) as f:
        text = f.read()
    assert '<freejoint name="root"/>' in text
    text = text.replace('<freejoint name="root"/>', "")
    spec_dir = os.path.dirname(path)
    tmp = os.path.join(spec_dir, "fixed." + os.path.basename(path))
    with open(tmp, "w") as f:
        f.write(text)
    m = mujoco.MjModel.from_xml_path(tmp)
    os.remove(tmp)
    m.opt.gravity[:] = gravity
    # Static loads only: damp every joint about critically for the whole chain beyond it
    # (its mass, or its moment of inertia about the joint), so the chain comes to rest sooner.
    # Damping does not move the equilibrium.
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    for j in range(m.njnt):
        b, dof = m.jnt_bodyid[j], m.jnt_dofadr[j]
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE:
            inertia = m.body_subtreemass[b]
        else:
            axis = d.xaxis[j]
            inertia = 0.0
            for c in range(b, m.nbody):
                r = d.xipos[c] - d.xanchor[j]
                r_perp = r - np.dot(r, axis) * axis
                rot = d.ximat[c].reshape(3, 3)
                inertia += m.body_mass[c] * np.dot(r_perp, r_perp) + axis @ rot @ np.diag(m.body_inertia[c]) @ rot.T @ axis
        m.dof_damping[dof] = 2.0 * np.sqrt(m.jnt_stiffness[j] * inertia)
    if not contacts:
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return m


def settle(m, d, force_body=None, wrench=None, max_time=400.0):
    """Step until the joints stop moving; the final data."""
    if force_body is not None:
        d.xfrc_applied[force_body] = wrench
    steps = int(round(1.0 / m.opt.timestep))
    t = 0.0
    while t < max_time:
        mujoco.mj_step(m, d, nstep=steps)
        t += 1.0
        if np.max(np.abs(d.qvel)) < 1e-9:
            break
    return t


def warnings_of(d):
    return [mujoco.mjtWarning(i).name for i, w in enumerate(d.warning) if w.number > 0]


def mass_properties_check(name, path, mass, com, inertia):
    m = mujoco.MjModel.from_xml_path(path)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    mujoco.mj_step(m, d, nstep=200)
    check(not warnings_of(d), f"{name}: MuJoCo loads and steps it without warnings {warnings_of(d)}")
    mujoco.mj_forward(m, d := mujoco.MjData(m))
    check(rel(m.body_subtreemass[1], mass) <= 1e-9, f"{name}: mass {m.body_subtreemass[1]} = report {mass}")
    c = R.T @ d.subtree_com[1]
    scale = max(abs(v) for v in com)
    check(max(abs(c[k] - com[k]) for k in range(3)) <= 1e-9 * scale, f"{name}: centre of mass {list(c)} = report {com}")
    # mj_comPos's cinert: each body's inertia about the subtree's centre of mass, world axes.
    total = np.zeros((3, 3))
    for b in range(1, m.nbody):
        ci = d.cinert[b]
        total += np.array([[ci[0], ci[3], ci[4]], [ci[3], ci[1], ci[5]], [ci[4], ci[5], ci[2]]])
    i_softbot = R.T @ total @ R
    want = np.array(inertia)
    err = np.max(np.abs(i_softbot - want)) / np.max(np.abs(want))
    check(err <= 1e-9, f"{name}: inertia tensor = report's to {err:.1e} relative")


def stiffness_checks(name, path, count, k_axial, k_bend_y, k_bend_z):
    # Axial: pull the last half along x, the first welded.
    m = fixed(path)
    d = mujoco.MjData(m)
    last = m.nbody - 1
    mujoco.mj_forward(m, d)
    x0 = d.xpos[last].copy()
    force = 0.01
    settle(m, d, last, [force, 0, 0, 0, 0, 0])
    k = force / (d.xpos[last][0] - x0[0])
    check(rel(k, k_axial) <= 0.01, f"{name}: axial load gives k = {k:.6g} N/m, report k_axial {k_axial:.6g} (within 1 %: {rel(k, k_axial):.2e})")
    # Bending: a pure moment on the last half; the rotation of its frame.
    for axis, k_seg, label in ((1, k_bend_z, "k_bend_z (vertical, MuJoCo y)"), (2, k_bend_y, "k_bend_y (lateral, MuJoCo z)")):
        m = fixed(path)
        d = mujoco.MjData(m)
        moment = 1e-3 * k_seg / count
        wrench = [0, 0, 0, 0, 0, 0]
        wrench[3 + axis] = moment
        settle(m, d, last, wrench)
        rot = d.xmat[last].reshape(3, 3)
        # The angle about `axis` (MuJoCo y or z), from the rotated frame's x axis.
        angle = np.arctan2(rot[0, 2], rot[0, 0]) if axis == 1 else np.arctan2(rot[1, 0], rot[0, 0])
        kb = moment / angle
        want = k_seg / count
        check(rel(kb, want) <= 0.01, f"{name}: moment gives {label} = {kb:.6g} N m/rad, segment's / {count} = {want:.6g} ({rel(kb, want):.2e})")


def sag_check(name, path):
    """Gravity on the chain, first half welded: the tip's drop against the chain's closed form
    (small angles: each hinge turns by its outboard weight's moment over its stiffness)."""
    m = fixed(path)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    last = m.nbody - 1
    xs = d.xpos.copy()
    com = d.xipos.copy()
    masses = m.body_mass.copy()
    drop_per_g = 0.0
    for j in range(m.njnt):
        if m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE or m.jnt_axis[j][1] == 0:
            continue
        b = m.jnt_bodyid[j]
        xj = xs[b][0]
        moment = sum(masses[c] * (com[c][0] - xj) for c in range(b, m.nbody))
        drop_per_g += moment / m.jnt_stiffness[j] * (com[last][0] - xj)
    # A gravity that drops the tip by 1e-5 of the body's length keeps the angles small.
    length = com[last][0] - xs[1][0]
    g = 1e-5 * length / drop_per_g
    m.opt.gravity[:] = (0, 0, -g)
    settle(m, d)
    drop = com[last][2] - d.xipos[last][2]
    want = g * drop_per_g
    check(rel(drop, want) <= 0.01, f"{name}: gravity sag of the tip {drop:.6e} m, closed form {want:.6e} m ({rel(drop, want):.2e})")


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def main():
    binary = sys.argv[1]
    out = tempfile.mkdtemp(prefix="softbot-mjcf-")
    cat = compile_spec(binary, "caterpillar.softbot", out)
    body = cat["body"][0]
    seg = cat["segments"][0]
    q = seg["quantities"]
    mass_properties_check("caterpillar.xml", os.path.join(out, "caterpillar.xml"), body["mass"], body["com"], body["inertia_tensor"])
    mass_properties_check("hitch_segment.xml", os.path.join(out, "hitch_segment.xml"), q["mass"], q["com"], q["inertia_tensor"])
    # Every spec's every segment: loads without warnings, mass properties of report.json.
    for spec in sorted(f for f in os.listdir(os.path.join(ROOT, "specs")) if f.endswith(".softbot")):
        d = tempfile.mkdtemp(prefix="softbot-mjcf-")
        if "smooth {" in open(os.path.join(ROOT, "specs", spec)).read():
            # A smooth spec: its MuJoCo model is not built yet (docs/simulation.md); softbot must
            # refuse it with the diagnostic and write no .xml.
            r = subprocess.run([binary, "compile", os.path.join(ROOT, "specs", spec), "-o", d, "--format", "json,mjcf"],
                               capture_output=True, text=True)
            refused = r.returncode == 1 and "its MuJoCo model is not built yet" in r.stderr
            check(refused and not any(f.endswith(".xml") for f in os.listdir(d)),
                  f"{spec}: smooth, so --format mjcf is refused with the diagnostic and no .xml is written (exit {r.returncode})")
            continue
        for s in compile_spec(binary, spec, d)["segments"]:
            sq = s["quantities"]
            mass_properties_check(f"{spec}: {s['name']}.xml", os.path.join(d, s["name"] + ".xml"), sq["mass"], sq["com"], sq["inertia_tensor"])
    stiffness_checks("caterpillar.xml", os.path.join(out, "caterpillar.xml"), body["count"], body["k_axial"], q["k_bend_y"], q["k_bend_z"])
    stiffness_checks("hitch_segment.xml", os.path.join(out, "hitch_segment.xml"), 1, q["k_axial"], q["k_bend_y"], q["k_bend_z"])
    sag_check("caterpillar.xml", os.path.join(out, "caterpillar.xml"))

    # Names match report.json.
    m = mujoco.MjModel.from_xml_path(os.path.join(out, "caterpillar.xml"))
    sites = {m.site(i).name for i in range(m.nsite)}
    check(sites == {a["name"] for a in body["anchors"]}, "caterpillar.xml: a site per anchor of report.json, same names")
    springs = [f"{s['from']}->{s['to']}" for s in body["springs"]]
    check([m.tendon(i).name for i in range(m.ntendon)] == springs, "caterpillar.xml: a tendon per spring of report.json")
    check([m.actuator(i).name for i in range(m.nu)] == springs, "caterpillar.xml: an actuator per spring of report.json")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    lengths = [d.ten_length[i] for i in range(m.ntendon)]
    err = max(rel(l, s["rest_length"]) for l, s in zip(lengths, body["springs"]))
    check(err <= 1e-9, f"caterpillar.xml: tendon lengths = report's rest lengths ({err:.1e})")

    # The example schedule crawls forward, the same on every run.
    xml = os.path.join(out, "caterpillar.xml")
    runs = []
    for i in range(2):
        r = run_script(xml, SCHEDULE, "--time", "10", "--json", os.path.join(out, f"crawl{i}.json"))
        check(r.returncode == 0, f"simulate: the example schedule runs ({r.stderr.strip()})")
        with open(os.path.join(out, f"crawl{i}.json")) as f:
            runs.append((r.stdout, json.load(f)))
    print(runs[0][0], end="")
    check(runs[0][1]["distance"] > 1e-3, f"simulate: the caterpillar crawls forward {runs[0][1]['distance'] * 1e3:.3f} mm in 10 s")
    check(runs[0] == runs[1], "simulate: two runs give the same numbers")
    check(runs[0][1]["positive_work"] > 0, "simulate: the SMA springs do work")

    # Bad input.
    def bad(schedule, expect, *extra):
        path = os.path.join(out, "bad.json")
        with open(path, "w") as f:
            f.write(schedule if isinstance(schedule, str) else json.dumps(schedule))
        r = run_script(xml, path, "--time", "1", *extra)
        check(r.returncode == 2 and expect in r.stderr and "Traceback" not in r.stderr,
              f"simulate: bad input exits 2 saying `{expect}` (got {r.returncode}: {r.stderr.strip()})")
    name = springs[0]
    bad({"period": 1, "actuators": [{"names": [name.replace("_1/", "_9/")], "on": 0, "off": 0.5}]}, "has no actuator")
    bad({"period": 1, "actuators": [{"names": [name], "on": -0.1, "off": 0.5}]}, "is negative")
    bad({"period": 1, "actuators": [{"names": [name], "on": 0.6, "off": 0.5}]}, "on < off")
    bad({"period": -1, "actuators": []}, "positive number")
    bad("{not json", "not valid JSON")
    r = run_script(xml, SCHEDULE, "--time", "-1")
    check(r.returncode == 2 and "non-negative" in r.stderr, f"simulate: a negative --time exits 2 ({r.stderr.strip()})")

    if FAILURES:
        print(f"{len(FAILURES)} MuJoCo check(s) failed", file=sys.stderr)
        return 1
    print("all MuJoCo checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
