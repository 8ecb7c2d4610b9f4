#!/usr/bin/env python3
"""The pictures of docs/simulation.md: the caterpillar's MJCF rendered by MuJoCo offscreen
(EGL) mid-crawl, and its centre of mass over time under the example schedule.

    MUJOCO_GL=egl python3 simulate/render.py OUTDIR/caterpillar.xml simulate/caterpillar_crawl.json docs/pictures
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import softbot_simulate  # noqa: E402


def main(xml, schedule, outdir):
    model = mujoco.MjModel.from_xml_path(xml)
    names = [model.actuator(i).name for i in range(model.nu)]
    period, pulses = softbot_simulate.load_schedule(schedule, names)
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, 540, 960)
    camera = mujoco.MjvCamera()
    camera.distance, camera.azimuth, camera.elevation = 0.26, 120.0, -22.0
    options = mujoco.MjvOption()
    options.geomgroup[:] = [1, 1, 0, 0, 0, 0]
    trace = []
    snapshot = 0.7 * period
    for step in range(int(round(10.0 / model.opt.timestep))):
        t = step * model.opt.timestep
        data.ctrl[:] = softbot_simulate.controls(t, period, pulses, model.nu)
        mujoco.mj_step(model, data)
        if step % 100 == 0:
            trace.append((data.time, *(data.subtree_com[1] * 1e3)))
        if abs(data.time - snapshot) < 0.5 * model.opt.timestep:
            camera.lookat[:] = data.subtree_com[1]
            renderer.update_scene(data, camera, options)
            plt.imsave(os.path.join(outdir, "caterpillar-mujoco.png"), renderer.render())
    t, x, _, z = zip(*trace)
    fig, ax = plt.subplots(figsize=(7, 3.2), dpi=110)
    ax.plot(t, [v - x[0] for v in x], label="x (forward)")
    ax.plot(t, [v - z[0] for v in z], label="z (up)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("centre of mass moved (mm)")
    ax.set_title("caterpillar.xml, simulate/caterpillar_crawl.json")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "caterpillar-crawl-com.png"))


if __name__ == "__main__":
    main(*sys.argv[1:4])
