#!/usr/bin/env python3
"""Run a softbot MJCF model (``softbot compile --format mjcf``) under an SMA on/off schedule.

    python3 softbot_simulate.py OUTDIR/caterpillar.xml schedule.json --time 10

The schedule (JSON) repeats every ``period`` seconds; each entry switches the named actuators
(report.json's springs, ``FROM->TO``) on at ``on`` and off at ``off`` seconds into the period
(the paper's "distinct on and off times for each of six actuator pairs")::

    {"period": 1.2,
     "actuators": [{"names": ["hitch_segment_1/sma->hitch_segment_2/sma", ...], "on": 0.0, "off": 0.4}]}

An actuator may appear in several entries (several pulses per period). It prints, and with
``--json`` writes, the distance the body's centre of mass travelled along +x (MuJoCo's x is
softbot's x), its sideways drift, and the actuators' mechanical work: ``work`` = ∫ Σ |f·v| dt
over the actuators (J), and ``positive_work`` = ∫ Σ max(0, −f·v) dt, the work the SMA springs
do by contracting. ``--trace FILE.csv`` writes t, x, y, z of the centre of mass.
Errors (an unknown actuator, a negative time, a schedule that is not valid JSON) exit 2 with
a message. Needs the ``mujoco`` package from PyPI (``pip install mujoco``) and numpy.
"""

import argparse
import json
import math
import sys


class ScheduleError(Exception):
    """A schedule that cannot be run: the message says why."""


def load_schedule(path, actuator_names):
    """The schedule in ``path`` as (period, [(actuator index, on, off), ...]), checked."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise ScheduleError(f"cannot read the schedule {path}: {e.strerror}")
    except json.JSONDecodeError as e:
        raise ScheduleError(f"{path}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}")
    if not isinstance(data, dict) or "period" not in data or "actuators" not in data:
        raise ScheduleError(f"{path}: expected an object with `period` (s) and `actuators` (a list)")
    period = data["period"]
    if not isinstance(period, (int, float)) or isinstance(period, bool) or not math.isfinite(period) or period <= 0:
        raise ScheduleError(f"{path}: `period` must be a positive number of seconds, not {period!r}")
    if not isinstance(data["actuators"], list):
        raise ScheduleError(f"{path}: `actuators` must be a list of {{names, on, off}} entries")
    index = {name: i for i, name in enumerate(actuator_names)}
    pulses = []
    for n, entry in enumerate(data["actuators"]):
        where = f"{path}: actuators[{n}]"
        if not isinstance(entry, dict) or not {"names", "on", "off"} <= entry.keys():
            raise ScheduleError(f"{where}: expected {{\"names\": [...], \"on\": s, \"off\": s}}")
        names = entry["names"]
        if isinstance(names, str):
            names = [names]
        for key in ("on", "off"):
            v = entry[key]
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise ScheduleError(f"{where}: `{key}` must be a number of seconds, not {v!r}")
            if v < 0:
                raise ScheduleError(f"{where}: `{key}` = {v} s is negative; times count from the start of the period")
        on, off = float(entry["on"]), float(entry["off"])
        if not on < off <= period:
            raise ScheduleError(f"{where}: need 0 <= on < off <= period ({period} s), got on = {on}, off = {off}")
        for name in names:
            if name not in index:
                near = sorted(actuator_names, key=lambda a: _distance(a, name))[:1]
                hint = f" (did you mean `{near[0]}`?)" if near else ""
                raise ScheduleError(f"{where}: the model has no actuator `{name}`{hint}; "
                                    f"its actuators: {', '.join(actuator_names) or 'none'}")
            pulses.append((index[name], on, off))
    return float(period), pulses


def _distance(a, b):
    """Edit distance, for the did-you-mean hint."""
    row = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, cb in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (ca != cb))
    return row[-1]


def controls(t, period, pulses, nu):
    """The on (1) / off (0) control of every actuator at time ``t``."""
    phase = math.fmod(t, period)
    ctrl = [0.0] * nu
    for i, on, off in pulses:
        if on <= phase < off:
            ctrl[i] = 1.0
    return ctrl


def simulate(model, period, pulses, duration, trace=None):
    """Run ``model`` for ``duration`` s under the schedule; the figures as a dict."""
    import mujoco
    import numpy as np

    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    root = 1  # the chain's first body; its subtree is the whole robot
    start = data.subtree_com[root].copy()
    work = positive = 0.0
    steps = int(round(duration / model.opt.timestep))
    for step in range(steps):
        t = step * model.opt.timestep
        data.ctrl[:] = controls(t, period, pulses, model.nu)
        mujoco.mj_step(model, data)
        power = data.actuator_force * data.actuator_velocity
        work += float(np.sum(np.abs(power))) * model.opt.timestep
        positive += float(np.sum(np.maximum(0.0, -power))) * model.opt.timestep
        if trace is not None and step % max(1, int(round(0.01 / model.opt.timestep))) == 0:
            trace.append((data.time, *data.subtree_com[root]))
    end = data.subtree_com[root]
    return {
        "time": steps * model.opt.timestep,
        "steps": steps,
        "distance": float(end[0] - start[0]),
        "drift": float(end[1] - start[1]),
        "com_start": [float(v) for v in start],
        "com_end": [float(v) for v in end],
        "work": work,
        "positive_work": positive,
    }


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("model", help="an MJCF file written by softbot compile --format mjcf")
    p.add_argument("schedule", help="the SMA on/off schedule (JSON)")
    p.add_argument("--time", type=float, required=True, help="seconds to simulate")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.add_argument("--trace", metavar="FILE", help="write t, x, y, z of the centre of mass (CSV)")
    args = p.parse_args(argv)
    if not math.isfinite(args.time) or args.time < 0:
        print(f"error: --time {args.time}: must be a non-negative number of seconds", file=sys.stderr)
        return 2
    try:
        import mujoco
    except ImportError:
        print("error: the mujoco package is missing: pip install mujoco", file=sys.stderr)
        return 2
    try:
        model = mujoco.MjModel.from_xml_path(args.model)
    except (ValueError, FileNotFoundError) as e:
        print(f"error: cannot load {args.model}: {e}", file=sys.stderr)
        return 2
    names = [model.actuator(i).name for i in range(model.nu)]
    try:
        period, pulses = load_schedule(args.schedule, names)
    except ScheduleError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    trace = [] if args.trace else None
    r = simulate(model, period, pulses, args.time, trace)
    print(f"simulated {r['time']:.4f} s ({r['steps']} steps of {model.opt.timestep:g} s)")
    print(f"distance travelled (centre of mass along +x): {r['distance'] * 1e3:.6f} mm")
    print(f"sideways drift: {r['drift'] * 1e3:.6f} mm")
    print(f"actuator work: {r['work'] * 1e3:.6f} mJ (of which contracting: {r['positive_work'] * 1e3:.6f} mJ)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(r, f, indent=1)
            f.write("\n")
    if trace is not None:
        with open(args.trace, "w", encoding="utf-8") as f:
            f.write("t,x,y,z\n")
            for row in trace:
                f.write(",".join(repr(float(v)) for v in row) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
