#!/usr/bin/env python3
"""posegeo quick start: the poses of a CMU run, embedded with classical MDS.

Loads trial 16_35 (run/jog) of the CMU data, computes the geodesic-approx
distance matrix of its frames at 12 Hz, embeds it in 2-D with classical MDS and
saves a figure: the run's cycle shows as a loop.

    PYTHONPATH=build/python /usr/bin/python3 examples/quickstart.py [OUT.png]

The data is found like the command line does (POSEGEO_DATA, ./data/cmu,
../shared/data/cmu). The data used here was obtained from mocap.cs.cmu.edu.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import posegeo  # noqa: E402


def main(out="quickstart.png"):
    data = posegeo.find_data_dir()
    trial = next(r for r in posegeo.read_manifest(data) if r["trial"] == "16_35")
    skeleton = posegeo.load_asf(os.path.join(data, trial["asf"]))
    motion = posegeo.load_amc(os.path.join(data, trial["file"]), skeleton, fps=trial["fps"])

    step = round(motion.fps / 12)  # 12 Hz: every 10th frame, as `posegeo matrix --fps 12`
    poses = motion.theta[::step]
    D = posegeo.pairwise(skeleton, poses, metric="geodesic-approx")
    D_angle = posegeo.pairwise(skeleton, poses, metric="angle")

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4), layout="constrained")
    for ax, M, name, unit in [(axes[0], D, "geodesic-approx", "ASF length units"),
                              (axes[1], D_angle, "angle", "radians")]:
        mds = posegeo.classical_mds(M, dims=2)
        x, y = mds.coordinates.T
        t = np.arange(len(x)) * step / motion.fps
        ax.plot(x, y, "-", color="0.8", zorder=1)
        points = ax.scatter(x, y, c=t, cmap="viridis", zorder=2)
        ax.set_title(f"{name}: first component {mds.first_component_share:.0%}")
        ax.set_xlabel(f"MDS 1 ({unit})")
        ax.set_ylabel("MDS 2")
        ax.set_aspect("equal", adjustable="datalim")
        print(f"{name}: {len(M)} poses, first MDS component {mds.first_component_share:.3f}")
    fig.colorbar(points, ax=axes, label="time (s)")
    fig.suptitle(f"CMU {trial['trial']} ({trial['description']}), {len(poses)} poses at 12 Hz")
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
