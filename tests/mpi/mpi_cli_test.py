#!/usr/bin/env python3
"""`posegeo matrix` and `posegeo knn` under mpirun: the same output bytes as one
process, for 1, 2 and 3 ranks (loopback, oversubscribed); a failure seen by one
rank only ends every rank with the single process's exit code and message and no
output; a rank killed mid-run ends the job with no output.

Usage: mpi_cli_test.py CASE   (ctest runs one case per test; label `mpi`).
Environment: POSEGEO_CLI (the executable), MPIEXEC (mpirun).
"""
import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BVH = os.path.join(HERE, "..", "data", "bvh", "mocapbank_walk.bvh")  # 120 frames, 54 dofs
CLI = os.environ["POSEGEO_CLI"]
MPIEXEC = os.environ.get("MPIEXEC", "mpirun")
ENV = dict(os.environ, OMP_NUM_THREADS="1")


def mpirun(ranks, args, **kw):
    cmd = [MPIEXEC, "-np", str(ranks), "--oversubscribe", "--bind-to", "none"]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + args


def run(cmd, cwd, timeout=120):
    p = subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def same_files_as_one_process(command, outputs, ranks=(1, 2, 3)):
    """Runs `command(out)` once plainly and under mpirun -np P; every file of
    `outputs(out)` must be byte-identical. Returns the single run's files."""
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run([CLI] + command(os.path.join(d, "one")), d)
        check(rc == 0, f"single process failed: {err}")
        one = {os.path.basename(f): read(f) for f in outputs(os.path.join(d, "one"))}
        for p in ranks:
            rc, out, err = run(mpirun(p, [CLI] + command(os.path.join(d, f"np{p}")) + ["--json"]), d)
            check(rc == 0, f"-np {p} failed ({rc}): {err}")
            j = json.loads(out)  # one JSON object: only rank 0 prints
            check(j["ranks"] == p, f"-np {p}: ranks = {j['ranks']}")
            for f in outputs(os.path.join(d, f"np{p}")):
                name = os.path.basename(f).replace(f"np{p}", "one")
                check(read(f) == one[name], f"-np {p}: {name} differs from the single process's")
            left = [f for f in os.listdir(d) if ".tmp." in f]
            check(not left, f"-np {p}: temporaries left: {left}")
        print(f"{' '.join(command('OUT'))}: -np {ranks} byte-identical ({len(one)} files)")
        return one


def matrix(metric, frames):
    def command(out):
        return ["matrix", BVH, BVH, "--metric", metric, "--frames", frames, "--threads", "2",
                "--out", out + ".npy", "--labels", out + ".tsv"]
    one = same_files_as_one_process(command, lambda out: [out + ".npy", out + ".tsv"])
    # The matrix itself: symmetric, zero diagonal, and the file's second copy of
    # each frame at distance 0 from the first (an independent property).
    with tempfile.NamedTemporaryFile(suffix=".npy") as f:
        f.write(one["one.npy"])
        f.flush()
        D = np.load(f.name)
    n = D.shape[0] // 2
    check(np.array_equal(D, D.T) and not np.diag(D).any(), "not symmetric with a zero diagonal")
    check(not np.diag(D[:n, n:]).any() and (D[:n, :n] == D[n:, n:]).all(), "the repeated motion differs")


def case_matrix_angle():
    matrix("angle", "0:120")


def case_matrix_geodesic_approx():
    matrix("geodesic-approx", "0:120")


def case_matrix_geodesic():
    matrix("geodesic", "0:16")


def case_knn_graph():
    def command(out):
        return ["knn", BVH, BVH, "--k", "5", "--metric", "geodesic-approx", "--exclude-window", "2",
                "--threads", "2", "--out", out]
    outs = lambda out: [out + ".indices.npy", out + ".distances.npy", out + ".rows.tsv"]
    same_files_as_one_process(command, outs)


def case_knn_query():
    def command(out):
        return ["knn", BVH, "--query", BVH + "@3", BVH + "@77", BVH, "--k", "4", "--metric", "geodesic",
                "--frames", "0:60", "--out", out]
    outs = lambda out: [out + ".indices.npy", out + ".distances.npy", out + ".rows.tsv"]
    same_files_as_one_process(command, outs, ranks=(2, 3))


def case_symlink_and_device_outputs():
    """Under mpirun, as in one process, a symlinked --out keeps the link and writes
    its target; a FIFO or device is refused (MPI-IO writes regular files) with
    exit 2 and left as it was."""
    with tempfile.TemporaryDirectory() as d:
        args = ["matrix", BVH, "--metric", "angle", "--frames", "0:40"]
        rc, _, err = run([CLI] + args + ["--out", os.path.join(d, "one.npy")], d)
        check(rc == 0, f"single process failed: {err}")
        os.makedirs(os.path.join(d, "real"))
        with open(os.path.join(d, "real", "D.npy"), "w") as f:
            f.write("old")  # posegeo follows a symlink only to an existing file
        os.symlink(os.path.join("real", "D.npy"), os.path.join(d, "link.npy"))
        rc, _, err = run(mpirun(2, [CLI] + args + ["--out", os.path.join(d, "link.npy")]), d)
        check(rc == 0, f"-np 2 into a symlink failed ({rc}): {err}")
        check(os.path.islink(os.path.join(d, "link.npy")), "the symlink was replaced")
        check(read(os.path.join(d, "real", "D.npy")) == read(os.path.join(d, "one.npy")),
              "the symlink's target differs from the single process's matrix")
        fifo = os.path.join(d, "pipe.npy")
        os.mkfifo(fifo)
        rc, _, err = run(mpirun(2, [CLI] + args + ["--out", fifo]), d)
        check(rc == 2, f"-np 2 --out FIFO: exit {rc}, stderr {err}")
        mine = [l for l in err.splitlines() if l.startswith("posegeo:")]
        check(len(mine) == 1 and "regular file" in mine[0], f"messages {mine}")
        check(stat.S_ISFIFO(os.lstat(fifo).st_mode), "the FIFO was replaced")
        print("symlinked --out written through its target; a FIFO refused under mpirun")


def case_bad_input_one_rank():
    """Rank 1 alone sees a truncated copy of the motion (a node's bad copy): every
    rank ends with exit 3 and the message the single process gives for that file,
    printed once, and no output."""
    with tempfile.TemporaryDirectory() as d:
        text = open(BVH).read()
        for r in range(3):
            os.makedirs(os.path.join(d, f"r{r}"))
            with open(os.path.join(d, f"r{r}", "walk.bvh"), "w") as f:
                f.write(text if r != 1 else text[: len(text) // 2] + "\n0.5 nan\n")
        out = os.path.join(d, "D.npy")
        args = ["matrix", "walk.bvh", "--metric", "geodesic-approx", "--out", out]
        rc1, _, err1 = run([CLI] + args, os.path.join(d, "r1"))
        check(rc1 == 3, f"single process on the bad copy: exit {rc1}")
        line = err1.strip().splitlines()[-1]
        check(line.startswith("posegeo: walk.bvh:"), f"single-process message: {line}")
        shell = 'cd "r$OMPI_COMM_WORLD_RANK" && exec "$0" "$@"'
        rc, out_, err = run(mpirun(3, ["sh", "-c", shell, CLI] + args), d)
        check(rc == 3, f"-np 3: exit {rc}, stderr {err}")
        mine = [l for l in err.splitlines() if l.startswith("posegeo:")]
        check(mine == [line], f"-np 3: messages {mine}, expected [{line}] once")
        check(sorted(os.listdir(d)) == ["r0", "r1", "r2"], f"output left: {os.listdir(d)}")
        print(f"bad copy on rank 1 of 3: exit 3, '{line}' once, no output")


def case_kill_one_rank():
    """Rank 1 is killed (SIGKILL) while the ranks compute an exact-geodesic matrix
    that takes a minute: mpirun ends the other ranks, exits non-zero, and nothing
    is written."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "D.npy")
        shell = 'echo $$ > "pid.$OMPI_COMM_WORLD_RANK" && exec "$0" "$@"'
        args = ["matrix", BVH, BVH, "--metric", "geodesic", "--threads", "1", "--out", out]
        p = subprocess.Popen(mpirun(2, ["sh", "-c", shell, CLI] + args), cwd=d, env=ENV,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        pid = {}
        t0 = time.time()
        while len(pid) < 2 and time.time() - t0 < 60:
            for r in (0, 1):
                f = os.path.join(d, f"pid.{r}")
                if r not in pid and os.path.exists(f) and open(f).read().strip():
                    pid[r] = int(open(f).read())
            time.sleep(0.05)
        check(len(pid) == 2, "the ranks did not start")
        time.sleep(1.5)  # loaded and computing (the matrix takes far longer)
        check(p.poll() is None, "the job ended before the kill")
        os.kill(pid[1], signal.SIGKILL)
        try:
            _, err = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            raise AssertionError("mpirun did not end within 60 s of the kill")
        check(p.returncode != 0, "mpirun exited 0 after a rank was killed")
        alive = True
        for _ in range(100):
            try:
                os.kill(pid[0], 0)
            except ProcessLookupError:
                alive = False
                break
            time.sleep(0.05)
        check(not alive, "rank 0 still runs after the job ended")
        left = sorted(f for f in os.listdir(d) if not f.startswith("pid."))
        check(not left, f"output left: {left}")
        print(f"rank 1 killed after {time.time() - t0:.1f} s: mpirun exit {p.returncode}, rank 0 ended, no output")


if __name__ == "__main__":
    globals()["case_" + sys.argv[1]]()
