#!/usr/bin/python3
"""Figures of `posegeo reproduce`: reads OUT/figures-data/*.json (and .npy) written by
the experiments, writes OUT/figures/*.png. Run as /usr/bin/python3 figures.py OUT.

A figure whose data is missing (its experiment was skipped) is left out with a note
on stdout; any other failure exits non-zero with the reason on stderr.
"""
import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import numpy as np
except ImportError as e:  # reported by the C++ side from the log
    sys.stderr.write("figures.py: matplotlib/numpy missing: %s\n" % e)
    sys.exit(4)

COLOURS = ["#1f77b4", "#d62728"]


def load(data_dir, name):
    path = os.path.join(data_dir, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def save(fig, out_dir, name):
    fig.savefig(os.path.join(out_dir, name), dpi=110, bbox_inches="tight")
    plt.close(fig)
    print("wrote figures/" + name)


def fig3a(d, data_dir, out_dir):
    trace = np.load(os.path.join(data_dir, d["trace_npy"]))
    x, y = np.array(d["x"]), np.array(d["y"])
    line, geo = np.array(d["line"]), np.array(d["geodesic"])
    fig, ax = plt.subplots(figsize=(6.2, 5))
    im = ax.pcolormesh(x, y, trace, shading="auto", cmap="viridis")
    fig.colorbar(im, ax=ax, label="trace($J^TJ$)  (length unit$^2$ / rad$^2$)")
    ax.plot(line[:, 0], line[:, 1], "o-", color="white", lw=2, ms=4, label="straight line (angles)")
    ax.plot(geo[:, 0], geo[:, 1], "s-", color="#ff7f0e", lw=2, ms=4, label="geodesic")
    ax.plot(line[[0, -1], 0], line[[0, -1], 1], "k*", ms=12, label="end poses")
    ex = d.get("explained", [0, 0])
    ax.set_xlabel("PC 1 of the sample points (%.0f %% of variance), rad" % (100 * ex[0]))
    ax.set_ylabel("PC 2 (%.0f %%), rad" % (100 * ex[1]))
    ax.set_title("Trial %s, frames %d and %d: r = %.4f" % (d["trial"], d["pair"][0], d["pair"][1], d["ratio"]))
    ax.legend(loc="best", fontsize=8, framealpha=0.8)
    save(fig, out_dir, "fig3a.png")


def fig3b(d, out_dir):
    r = np.array(d["ratios"])
    fig, ax = plt.subplots(figsize=(6, 4))
    lo = min(r.min(), 0.94)
    ax.hist(r, bins=np.linspace(lo - 0.005, 1.0005, 30), color="#4c72b0", edgecolor="white")
    ax.axvline(0.94, color="gray", ls="--", lw=1, label="paper's smallest r (0.94)")
    ax.set_xlabel("r = L(geodesic) / L(straight line),  N = %d" % d["segments"])
    ax.set_ylabel("pairs")
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_title("%d random pairs of frames of trial %s (min %.4f, median %.4f)"
                 % (len(r), d["trial"], r.min(), np.median(r)), fontsize=10)
    ax.legend(fontsize=8)
    save(fig, out_dir, "fig3b.png")


def fig4ab(d, out_dir):
    labels = np.array(d["labels"])
    for key, name, title in [("angle", "fig4a.png", "angle measure"),
                             ("geodesic-approx", "fig4b.png", "geodesic approximation (N = 10)")]:
        c = np.array(d[key]["coordinates"])
        fig, ax = plt.subplots(figsize=(5.2, 4.6))
        for k in (0, 1):
            m = labels == k
            ax.scatter(c[m, 0], c[m, 1], s=12, color=COLOURS[k], alpha=0.8,
                       label="person %s (%s)" % (d["persons"][k], d["trials"][k]))
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("MDS 1")
        ax.set_ylabel("MDS 2")
        ax.set_title("%s: person silhouette %.2f" % (title, d[key]["person_silhouette"]), fontsize=10)
        ax.legend(fontsize=8)
        save(fig, out_dir, name)


def fig4c(d, out_dir):
    a, g = np.array(d["angle"]), np.array(d["geodesic-approx"])
    fig, ax = plt.subplots(figsize=(6, 4))
    bins = np.linspace(0, 1, 26)
    ax.hist(a, bins=bins, alpha=0.6, color=COLOURS[0], label="angle (median %.0f %%)" % (100 * np.median(a)))
    ax.hist(g, bins=bins, alpha=0.6, color=COLOURS[1],
            label="geodesic-approx (median %.0f %%)" % (100 * np.median(g)))
    ax.set_xlabel("share of the first MDS component")
    ax.set_ylabel("trials")
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_title("%d trials, Mann–Whitney p = %.2g" % (len(a), d["mann_whitney_p"]), fontsize=10)
    ax.legend(fontsize=8)
    save(fig, out_dir, "fig4c.png")


def fig1b(d, out_dir):
    edges = d["edges"]
    fig, axes = plt.subplots(1, 2, figsize=(8, 5.6), sharex=True, sharey=True)
    for ax, key, title in [(axes[0], "euclidean_mean", "Euclidean mean of joint positions\n(largest bone-length error %.0f %%)"
                            % (100 * d["euclidean_max_error"])),
                           (axes[1], "intrinsic_mean", "intrinsic mean (geodesic-approx)\n(largest bone-length error %.0e, rounding)"
                            % d["intrinsic_max_error"])]:
        for s in d["samples"]:
            p = np.array(s)
            for i, j in edges:
                ax.plot(p[[i, j], 0], p[[i, j], 1], color="0.82", lw=1)
        p = np.array(d[key])
        for i, j in edges:
            ax.plot(p[[i, j], 0], p[[i, j], 1], color="k", lw=2.2)
        ax.plot(p[:, 0], p[:, 1], "o", color="#d62728", ms=3)
        ax.set_title(title, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlabel("x (length unit)")
    axes[0].set_ylabel("y, up (length unit)")
    fig.suptitle("Mean pose of jumping jacks, trial %s (grey: frames of the sequence)" % d["trial"], fontsize=11,
                 y=1.02)
    save(fig, out_dir, "fig1b.png")


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: figures.py OUT\n")
        return 2
    out = sys.argv[1]
    data_dir = os.path.join(out, "figures-data")
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    jobs = [("fig3a.json", lambda d: fig3a(d, data_dir, fig_dir)),
            ("fig3b.json", lambda d: fig3b(d, fig_dir)),
            ("fig4ab.json", lambda d: fig4ab(d, fig_dir)),
            ("fig4c.json", lambda d: fig4c(d, fig_dir)),
            ("fig1b.json", lambda d: fig1b(d, fig_dir))]
    for name, draw in jobs:
        d = load(data_dir, name)
        if d is None:
            print("no %s: figure left out (experiment skipped)" % name)
            continue
        draw(d)
    return 0


if __name__ == "__main__":
    sys.exit(main())
