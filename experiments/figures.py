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


def fig3a(d, data_dir, out_dir, name):
    trace = np.load(os.path.join(data_dir, d["trace_npy"]))
    x, y = np.array(d["x"]), np.array(d["y"])
    line, geo = np.array(d["line"]), np.array(d["geodesic"])
    fig, ax = plt.subplots(figsize=(6.2, 5))
    im = ax.pcolormesh(x, y, trace, shading="auto", cmap="viridis")
    fig.colorbar(im, ax=ax, label="trace($J^TJ$)  (length unit$^2$ / rad$^2$)")
    ax.plot(line[:, 0], line[:, 1], "o-", color="white", lw=2, ms=4, label="straight line (angles)")
    eps = d.get("epsilon")
    ax.plot(geo[:, 0], geo[:, 1], "s-", color="#ff7f0e", lw=2, ms=4,
            label="geodesic, no regularisation (ε = 0)" if "geodesic_regularized" in d else "geodesic")
    if "geodesic_regularized" in d:
        reg = np.array(d["geodesic_regularized"])
        ax.plot(reg[:, 0], reg[:, 1], "^-", color="#e377c2", lw=2, ms=4,
                label="geodesic, regularised (ε = %g)" % eps)
    ax.plot(line[[0, -1], 0], line[[0, -1], 1], "k*", ms=12, label="end poses")
    ex = d.get("explained", [0, 0])
    ax.set_xlabel("PC 1 of the sample points (%.0f %% of variance), rad" % (100 * ex[0]))
    ax.set_ylabel("PC 2 (%.0f %%), rad" % (100 * ex[1]))
    ax.set_title("%s: trial %s, frames %d and %d, r = %.4f"
                 % (d.get("which", "pair"), d["trial"], d["pair"][0], d["pair"][1], d["ratio"]), fontsize=10)
    ax.legend(loc="best", fontsize=8, framealpha=0.8)
    save(fig, out_dir, name)


def fig_ratio_trials(d, out_dir):
    mins = np.array([t["min"] for t in d["per_trial"]])
    fig, ax = plt.subplots(figsize=(6.4, 4))
    lo = min(mins.min(), 0.94)
    ax.hist(mins, bins=np.linspace(lo - 0.005, 1.0, 30), color="#4c72b0", edgecolor="white",
            label="walking trials (%d)" % len(mins))
    ax.axvline(0.94, color="k", ls="--", lw=1.2, label="paper's smallest r (0.94)")
    main = [t for t in d["per_trial"] if t["trial"] == d["main_trial"]]
    if main:
        ax.axvline(main[0]["min"], color="#d62728", lw=1.5, label="%s (§3.1's trial)" % d["main_trial"])
    ax.set_xlabel("smallest r over %d random pairs of one trial" % d["pairs"])
    ax.set_ylabel("trials")
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_title("%d of %d walking trials reach a smallest r ≥ 0.94" % ((mins >= 0.94).sum(), len(mins)),
                 fontsize=10)
    ax.legend(fontsize=8)
    save(fig, out_dir, "fig_ratio_trials.png")


def fig_solver_effort(d, out_dir):
    steps = [e for e in d["effort"] if e["iterations"] != "converged"]
    conv = [e for e in d["effort"] if e["iterations"] == "converged"]
    it = np.array([e["iterations"] for e in steps], dtype=float)
    fig, ax = plt.subplots(figsize=(6.4, 4))
    ax.plot(it, [e["min"] for e in steps], "o-", color="#d62728", label="smallest r, gradient descent")
    ax.plot(it, [e["median"] for e in steps], "s-", color="#1f77b4", label="median r, gradient descent")
    if conv:
        ax.axhline(conv[0]["min"], color="#d62728", ls=":", lw=1.2, label="smallest r, converged trust region")
        ax.axhline(conv[0]["median"], color="#1f77b4", ls=":", lw=1.2, label="median r, converged trust region")
    ax.axhline(0.94, color="k", ls="--", lw=1, label="paper's smallest r (0.94)")
    ax.set_xscale("log")
    ax.set_xticks(it)
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.set_xlabel("gradient-descent iterations (Armijo backtracking, from the straight line)", fontsize=9)
    ax.set_ylabel("r = L(curve) / L(straight line)")
    ax.set_title("Trial %s, the same %d pairs: r against solver effort" % (d["trial"], d["pairs"]), fontsize=10)
    ax.legend(fontsize=7.5)
    save(fig, out_dir, "fig_solver_effort.png")


MEASURES = ["angle", "position", "spheres", "geodesic-approx", "geodesic"]
MEASURE_COLOURS = {"angle": "#1f77b4", "position": "#2ca02c", "spheres": "#9467bd",
                   "geodesic-approx": "#d62728", "geodesic": "#ff7f0e", "angle-without-extremities": "#17becf"}


def fig_draws(d, out_dir):
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.8), sharey="row")
    for col, (key, title) in enumerate([("all", "every trial tested"),
                                        ("walking_only", "walking trials tested (the paper's protocol)")]):
        block = d["random"][key]
        for row, (acc, label) in enumerate([("sequence", "sequence accuracy"), ("frame", "frame accuracy")]):
            ax = axes[row][col]
            for m in MEASURES:
                if m not in block:
                    continue
                v = 100 * np.array(block[m][acc])
                bins = np.arange(-2.5, 103, 5) if acc == "sequence" else np.linspace(50, 100, 51)
                ax.hist(v, bins=bins, histtype="step", lw=1.6, color=MEASURE_COLOURS[m],
                        weights=np.full(len(v), 1.0 / len(v)), label="%s (mean %.1f %%)" % (m, v.mean()))
            if acc == "sequence":
                ax.axvline(90, color="#1f77b4", ls="--", lw=1)
                ax.axvline(100, color="#d62728", ls="--", lw=1)
                ax.set_xlim(40, 102)
            ax.set_xlabel(label + " (%)")
            ax.set_ylabel("share of draws")
            ax.set_title("%s, %d draws of %d + %d trials" % (title, d["draws"], d["k"], d["k"]), fontsize=9)
            ax.legend(fontsize=7)
    fig.suptitle("§3.3 over random draws of the trials (dashed: the paper's 90 % angle, 100 % geodesic-approx)",
                 fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "fig_draws.png")


def fig_bandwidth_scan(d, out_dir, name, title):
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    n = d["grid_points"]
    t = np.linspace(0, 1, n)
    for m in MEASURES + ["angle-without-extremities"]:
        if m not in d:
            continue
        tasks = d[m]["tasks"]
        acc = np.array([[np.nan if a is None else a for a in task["accuracies"]] for task in tasks], dtype=float)
        if acc.size == 0:
            continue
        mean = np.nanmean(acc, axis=0)
        ax.plot(t, 100 * mean, "o-", lw=1.8, ms=3, color=MEASURE_COLOURS.get(m, "k"), label=m)
    if "baseline" in d:
        ax.axhline(100 * d["baseline"], color="0.4", ls=":", lw=1.2, label="all frames in one cluster")
    ax.set_xlabel("bandwidth h, as its place in each task's two-cluster range\n"
                  "(log h from the smallest, 0, to the largest, 1, that gives two clusters)", fontsize=9)
    ax.set_ylabel("accuracy (%), mean over tasks")
    ax.set_title(title + " (%d tasks)" % d["tasks"], fontsize=9.5)
    ax.legend(fontsize=7.5)
    save(fig, out_dir, name)


def fig_clustering_follows(d, out_dir):
    ms = [m for m in MEASURES + ["angle-without-extremities"] if m in d["walk_run"]]
    x = np.arange(len(ms))
    fig, ax = plt.subplots(figsize=(7, 4))
    wr = [100 * (d["walk_run"][m] or 0) for m in ms]
    ph = [100 * (d["phase"][m] or 0) for m in ms]
    ax.bar(x - 0.2, wr, 0.4, color="#4c72b0", label="agreement with walk / run")
    ax.bar(x + 0.2, ph, 0.4, color="#dd8452", label="agreement with the gait phase (lfemur.rx > rfemur.rx)")
    if d.get("walk_run_baseline") is not None:
        ax.axhline(100 * d["walk_run_baseline"], color="#4c72b0", ls=":", lw=1, label="walk/run: all in one cluster")
    if d.get("phase_baseline") is not None:
        ax.axhline(100 * d["phase_baseline"], color="#dd8452", ls=":", lw=1, label="phase: all in one cluster")
    ax.set_xticks(x)
    ax.set_xticklabels(ms, rotation=15, fontsize=8)
    ax.set_ylim(40, 100)
    ax.set_ylabel("share of frames, best matching (%)")
    ax.set_title("What medoid-shift's two clusters follow (mean over %d tasks)" % d["tasks"], fontsize=10)
    ax.legend(fontsize=7.5, loc="upper right")
    save(fig, out_dir, "fig_clustering_follows.png")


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
    for key, name, title, unit in [("angle", "fig4a.png", "angle measure", "rad"),
                                   ("geodesic-approx", "fig4b.png", "geodesic approximation (N = 10)",
                                    "length unit")]:
        c = np.array(d[key]["coordinates"])
        fig, ax = plt.subplots(figsize=(5.2, 4.6))
        for k in (0, 1):
            m = labels == k
            ax.scatter(c[m, 0], c[m, 1], s=12, color=COLOURS[k], alpha=0.8,
                       label="person %s (%s)" % (d["persons"][k], d["trials"][k]))
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("MDS 1 (%s)" % unit)
        ax.set_ylabel("MDS 2 (%s)" % unit)
        ax.set_title("%s: person silhouette %.2f" % (title, d[key]["person_silhouette"]), fontsize=10)
        ax.legend(fontsize=8)
        save(fig, out_dir, name)


def fig4c(d, out_dir):
    a, g = np.array(d["angle"]), np.array(d["geodesic-approx"])
    fig, ax = plt.subplots(figsize=(6, 4))
    bins = np.linspace(0, 1, 21)  # the report's "histogram peak": 20 bins of 5 %
    ax.hist(a, bins=bins, alpha=0.6, color=COLOURS[0], weights=np.full(len(a), 1.0 / len(a)),
            label="angle (median %.0f %%)" % (100 * np.median(a)))
    ax.hist(g, bins=bins, alpha=0.6, color=COLOURS[1], weights=np.full(len(g), 1.0 / len(g)),
            label="geodesic-approx (median %.0f %%)" % (100 * np.median(g)))
    ax.set_xlabel("share of the first MDS component (5 % bins)")
    ax.set_ylabel("fraction of trials")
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
    jobs = [("fig3a.json", lambda d: fig3a(d, data_dir, fig_dir, "fig3a.png")),
            ("fig3a_worst.json", lambda d: fig3a(d, data_dir, fig_dir, "fig3a_worst.png")),
            ("fig3b.json", lambda d: fig3b(d, fig_dir)),
            ("ratio_trials.json", lambda d: fig_ratio_trials(d, fig_dir)),
            ("solver_effort.json", lambda d: fig_solver_effort(d, fig_dir)),
            ("classification_draws.json", lambda d: fig_draws(d, fig_dir)),
            ("clustering_scan.json", lambda d: fig_bandwidth_scan(d, fig_dir, "fig_bandwidth_scan.png",
                                                                 "§3.4 trials, accuracy over the bandwidths")),
            ("clustering_scan_one_person.json",
             lambda d: fig_bandwidth_scan(d, fig_dir, "fig_bandwidth_scan_one_person.png",
                                          "One person's trials, accuracy over the bandwidths")),
            ("clustering_scan_exact.json",
             lambda d: fig_bandwidth_scan(d, fig_dir, "fig_bandwidth_scan_exact.png",
                                          "§3.4 trials with the exact geodesic, accuracy over the bandwidths")),
            ("clustering_follows.json", lambda d: fig_clustering_follows(d, fig_dir)),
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
