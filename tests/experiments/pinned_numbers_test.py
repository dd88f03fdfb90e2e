#!/usr/bin/python3
"""The reproduced numbers, pinned (issue 11).

Runs `posegeo reproduce [--quick]` on the default data and compares results.json
with the values below, which are the values of the README's tables ("What
`reproduce` finds"). Each README cell must read exactly as given, so a deliberate
change of result updates the README and this file together. The tolerances are
tighter than any real change of result: the runs are the same bits for any thread
count, and the tolerances only absorb other CPUs' last bits.

Usage: pinned_numbers_test.py quick|full   (POSEGEO_CLI = the posegeo executable)
"""
import json
import os
import subprocess
import sys
import tempfile

# (path in results.json, value, tolerance, the README's text for it)
PINNED = {
    "quick": [
        ("ratio.min", 0.94367, 0.0005, "min r 0.944"),
        ("ratio.median", 0.97855, 0.0005, "median\n0.979"),
        ("mds_first_component.angle.histogram_mode", 0.425, 1e-9, "peaks 42.5 %"),
        ("mds_first_component.geodesic-approx.histogram_mode", 0.775, 1e-9, "and 77.5 %"),
        ("classification.angle.sequence_accuracy", 1.0, 1e-9, "1-NN 100 % for both"),
        ("classification.geodesic-approx.sequence_accuracy", 1.0, 1e-9, "1-NN 100 % for both"),
        ("clustering.angle.mean_accuracy", 0.61747, 0.0005, "medoid-shift angle 61.7 %"),
        ("clustering.geodesic-approx.mean_accuracy", 0.54422, 0.0005, "geodesic-approx 54.4 %"),
    ],
    "full": [
        ("ratio.min", 0.87374, 0.0005, "min 0.874, median 0.971"),
        ("ratio.median", 0.97052, 0.0005, "min 0.874, median 0.971"),
        ("ratio.per_trial_summary.reaching", 42, 0, "42 of 81 trials reach 0.94"),
        ("ratio.per_trial_summary.trials", 81, 0, "42 of 81 trials reach 0.94"),
        ("ratio.per_trial_summary.median_of_minima", 0.94309, 0.0005, "median of the minima 0.943"),
        ("ratio.solver_effort.0.min", 0.98711, 0.0005, "min r 0.987 after 5 iterations"),
        ("ratio.solver_effort.1.min", 0.93707, 0.0005, "0.937 after 10"),
        ("ratio.solver_effort.4.min", 0.90206, 0.0005, "0.902 after 200"),
        ("ratio.held_dofs.groups.0.worst_pair_held", 0.99240, 0.0005, "from 0.874 to 0.992"),
        ("geodesic_regularization.max_relative_length_change", 5.73e-08, 1e-08, "lengths change by ≤ 5.7e-08"),
        ("geodesic_regularization.largest_dof_excursion.before", 1.9556, 0.005, "1.96 → 0.08 rad"),
        ("geodesic_regularization.largest_dof_excursion.after", 0.0808, 0.005, "1.96 → 0.08 rad"),
        ("mds_first_component.angle.histogram_mode", 0.375, 1e-9, "angle 37.5 % (51 %)"),
        ("mds_first_component.angle.median", 0.50900, 0.005, "angle 37.5 % (51 %)"),
        ("mds_first_component.geodesic-approx.histogram_mode", 0.775, 1e-9, "geodesic-approx 77.5 % (72 %)"),
        ("mds_first_component.geodesic-approx.median", 0.72275, 0.005, "geodesic-approx 77.5 % (72 %)"),
        ("mds_first_component.mann_whitney_p", 1.8028e-15, 5e-17, "p = 1.8e-15"),
        ("mds_two_persons.angle.person_silhouette", 0.50805, 0.005, "angle 0.51, geodesic-approx 0.22"),
        ("mds_two_persons.geodesic-approx.person_silhouette", 0.22138, 0.005, "angle 0.51, geodesic-approx 0.22"),
        ("classification.angle.sequence_accuracy", 0.95, 1e-9, "angle 95 % (90.3 %)"),
        ("classification.angle.frame_accuracy", 0.90306, 0.0005, "angle 95 % (90.3 %)"),
        ("classification.geodesic-approx.sequence_accuracy", 0.95, 1e-9, "geodesic-approx 95 % (91.8 %)"),
        ("classification.geodesic-approx.frame_accuracy", 0.91837, 0.0005, "geodesic-approx 95 % (91.8 %)"),
        ("classification.angle.walking_only.sequence_accuracy", 0.9, 1e-9, "angle 90 %, geodesic-approx 90 %"),
        ("classification.geodesic-approx.walking_only.sequence_accuracy", 0.9, 1e-9, "angle 90 %, geodesic-approx 90 %"),
        ("classification.draws.gap_at_least_10.geodesic_better", 0.02, 1e-9, "for geodesic-approx in 2.0 % of draws"),
        ("classification.draws.gap_at_least_10.angle_better", 0.0, 1e-9, "for angle in 0 %"),
        ("classification.draws.paper_pair", 0.01, 1e-9, "the paper's pair 1.0 %"),
        ("classification.draws.walking_only.gap_at_least_10.geodesic_better", 0.08, 1e-9, "8.0 % / 2.3 %"),
        ("classification.draws.walking_only.gap_at_least_10.angle_better", 0.02333, 0.0005, "8.0 % / 2.3 %"),
        ("classification.draws.walking_only.paper_pair", 0.06333, 0.0005, "the pair 6.3 %"),
        ("clustering.angle.mean_accuracy", 0.70969, 0.0005, "angle 71.0 %, geodesic-approx 56.1 %"),
        ("clustering.geodesic-approx.mean_accuracy", 0.56090, 0.0005, "angle 71.0 %, geodesic-approx 56.1 %"),
        ("clustering.baseline.mean_accuracy", 0.72335, 0.0005, "baseline 72.3 %"),
        ("clustering.bandwidth_scan.angle.min", 0.68536, 0.0005, "angle 68.5 – 73.5 %"),
        ("clustering.bandwidth_scan.angle.max", 0.73456, 0.0005, "angle 68.5 – 73.5 %"),
        ("clustering.bandwidth_scan.geodesic-approx.min", 0.54304, 0.0005, "geodesic-approx 54.3 – 57.9 %"),
        ("clustering.bandwidth_scan.geodesic-approx.max", 0.57938, 0.0005, "geodesic-approx 54.3 – 57.9 %"),
        ("clustering.equal_length.angle", 0.96601, 0.0005, "angle 96.6 %, geodesic-approx 76.4 %"),
        ("clustering.equal_length.geodesic-approx", 0.76428, 0.0005, "angle 96.6 %, geodesic-approx 76.4 %"),
        ("clustering.phase_agreement.geodesic-approx", 0.85044, 0.0005, "geodesic-approx 85.0 %, position 85.3 %"),
        ("clustering.phase_agreement.position", 0.85340, 0.0005, "geodesic-approx 85.0 %, position 85.3 %"),
        ("clustering.phase_agreement.angle", 0.65884, 0.0005, "angle 65.9 %"),
        ("clustering.without_extremities.angle", 0.63221, 0.0005, "| 63.2 % |"),
        ("mean_pose.euclidean_mean.max_relative_bone_error", 0.54858, 0.005, "Euclidean mean 55 %"),
    ],
}


def lookup(results, path):
    value = results
    for key in path.split("."):
        value = value[int(key)] if isinstance(value, list) else value[key]
    return value


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in PINNED:
        sys.stderr.write("usage: pinned_numbers_test.py quick|full\n")
        return 2
    which = sys.argv[1]
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    cli = os.path.abspath(os.environ.get("POSEGEO_CLI", os.path.join(root, "build", "posegeo")))
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    with tempfile.TemporaryDirectory() as out:
        cmd = [cli, "reproduce", "--no-figures", "--out", out] + (["--quick"] if which == "quick" else [])
        # From the project root: the data is found as a user's run finds it.
        run = subprocess.run(cmd, cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if run.returncode != 0:
            sys.stderr.write("%s failed (%d):\n%s\n" % (" ".join(cmd), run.returncode, run.stderr[-4000:]))
            return 1
        with open(os.path.join(out, "results.json")) as f:
            results = json.load(f)
    failures = []
    for path, want, tol, text in PINNED[which]:
        try:
            got = lookup(results, path)
        except (KeyError, IndexError, TypeError):
            failures.append("%s: missing from results.json" % path)
            continue
        if not isinstance(got, (int, float)) or abs(got - want) > tol:
            failures.append("%s: %r, pinned %r ± %g" % (path, got, want, tol))
        if text is not None and text not in readme:
            failures.append("%s: the README does not say %r" % (path, text))
    for f in failures:
        print("FAIL " + f)
    print("%d of %d pinned numbers of `reproduce%s` hold" %
          (len(PINNED[which]) - len(failures), len(PINNED[which]), " --quick" if which == "quick" else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
