"""posegeo.knn and posegeo.knn_graph against brute force on posegeo.pairwise /
posegeo.cross (same rows, same distances bit for bit), and the graph in
scikit-learn as a precomputed neighbourhood graph."""

import numpy as np
import pytest
import scipy.sparse

import posegeo


@pytest.fixture(scope="module")
def cmu16():
    data = posegeo.find_data_dir()
    skel = posegeo.load_asf(f"{data}/subjects/16/16.asf")
    walk = posegeo.load_amc(f"{data}/subjects/16/16_15.amc.gz", skel).theta[::8]
    run = posegeo.load_amc(f"{data}/subjects/16/16_35.amc.gz", skel).theta[::8]
    theta = np.vstack([walk, run])
    trial = np.r_[np.zeros(len(walk), np.int64), np.ones(len(run), np.int64)]
    frame = np.r_[np.arange(len(walk)), np.arange(len(run))].astype(np.int64) * 8
    return skel, theta, trial, frame


def brute(D, k, excluded):
    idx = np.empty((D.shape[0], k), np.int64)
    dist = np.empty((D.shape[0], k))
    for q in range(D.shape[0]):
        cand = [(D[q, j], j) for j in range(D.shape[1]) if not excluded(q, j)]
        cand.sort()
        idx[q] = [j for _, j in cand[:k]]
        dist[q] = [d for d, _ in cand[:k]]
    return idx, dist


@pytest.mark.parametrize("metric", ["angle", "position", "spheres", "geodesic-approx"])
@pytest.mark.parametrize("k", [1, 10])
def test_graph_equals_brute_force(cmu16, metric, k):
    skel, theta, trial, frame = cmu16
    D = posegeo.pairwise(skel, theta, metric=metric)
    idx, dist, st = posegeo.knn(skel, theta, k=k, metric=metric, stats=True)
    bi, bd = brute(D, k, lambda q, j: q == j)
    assert idx.dtype == np.int64 and idx.shape == (len(theta), k)
    np.testing.assert_array_equal(idx, bi)
    np.testing.assert_array_equal(dist, bd)  # exact
    assert st["pairs_total"] == len(theta) * (len(theta) - 1)
    assert st["pairs_evaluated"] < st["pairs_total"]
    idx, dist = posegeo.knn(skel, theta, k=k, metric=metric, groups=trial)
    bi, bd = brute(D, k, lambda q, j: trial[q] == trial[j])
    np.testing.assert_array_equal(idx, bi)
    np.testing.assert_array_equal(dist, bd)
    idx, dist = posegeo.knn(skel, theta, k=k, metric=metric, groups=trial, frames=frame, window=40)
    bi, bd = brute(D, k, lambda q, j: trial[q] == trial[j] and abs(frame[q] - frame[j]) <= 40)
    np.testing.assert_array_equal(idx, bi)
    np.testing.assert_array_equal(dist, bd)


def test_queries_equal_cross(cmu16):
    skel, theta, trial, _ = cmu16
    q = theta[::7] + 0.01
    D = posegeo.cross(skel, q, theta, metric="geodesic-approx")
    idx, dist = posegeo.knn(skel, theta, q, k=5)
    bi, bd = brute(D, 5, lambda a, b: False)
    np.testing.assert_array_equal(idx, bi)
    np.testing.assert_array_equal(dist, bd)
    with pytest.raises(ValueError):
        posegeo.knn(skel, theta, q, k=len(theta) + 1)
    with pytest.raises(ValueError):
        posegeo.knn(skel, theta, q, k=3, groups=trial)  # query_groups missing


def test_graph_in_scikit_learn(cmu16):
    sklearn = pytest.importorskip("sklearn")  # noqa: F841
    from sklearn.cluster import DBSCAN
    from sklearn.manifold import Isomap

    skel, theta, trial, _ = cmu16
    G = posegeo.knn_graph(skel, theta, k=10)
    assert isinstance(G, scipy.sparse.csr_matrix) and G.shape == (len(theta), len(theta))
    assert G.nnz == 10 * len(theta)
    D = posegeo.pairwise(skel, theta)
    rows = np.repeat(np.arange(len(theta)), 10)
    np.testing.assert_array_equal(G.data, D[rows, G.indices])
    # DBSCAN on the precomputed graph: the walk and the run are separate clusters.
    eps = float(np.median(G.data)) * 2
    labels = DBSCAN(eps=eps, min_samples=3, metric="precomputed").fit_predict(G)
    for t in (0, 1):
        own = labels[trial == t]
        own = own[own >= 0]
        assert len(own) > 0.5 * np.sum(trial == t)
        assert not set(own) & set(labels[(trial != t) & (labels >= 0)])
    # Isomap of the walk alone (one connected cycle).
    walk = trial == 0
    Gw = posegeo.knn_graph(skel, theta[walk], k=8)
    # scikit-learn counts a sample as its own neighbour: n_neighbors <= k - 1.
    Y = Isomap(n_neighbors=7, n_components=2, metric="precomputed").fit_transform(Gw)
    assert Y.shape == (int(walk.sum()), 2) and np.all(np.isfinite(Y))


@pytest.mark.parametrize("with_callback", [False, True])
@pytest.mark.parametrize("graph", [False, True])
def test_knn_stops_on_ctrl_c(two_bone, with_callback, graph):
    # A geodesic k-NN (k = 200: the bound prunes little) over 3000 random rows lasts
    # a minute (on two cores) unless stopped; Ctrl-C after 0.3 s must end it at the next block
    # of queries (the 30 s here bounds a hang, it is not a benchmark), with or without
    # a callback.
    import os
    import signal
    import threading
    import time

    db = np.random.default_rng(7).uniform(-1, 1, (3000, two_bone.dofs))

    def interrupt():
        time.sleep(0.3)
        os.kill(os.getpid(), signal.SIGINT)

    old = signal.signal(signal.SIGINT, signal.default_int_handler)  # (a background shell ignores SIGINT)
    try:
        threading.Thread(target=interrupt, daemon=True).start()
        progress = (lambda done, total: None) if with_callback else None
        start = time.monotonic()
        with pytest.raises(KeyboardInterrupt):
            posegeo.knn(two_bone, db, None if graph else db.copy(), k=200, metric="geodesic", threads=1,
                        progress=progress)
        assert time.monotonic() - start < 30
    finally:
        signal.signal(signal.SIGINT, old)


def test_knn_checks_k_before_allocating(two_bone):
    # queries x k results would be 16 GB: refused as a usage error, not MemoryError.
    db = np.zeros((10, two_bone.dofs))
    with pytest.raises(ValueError, match="k = 100000000 but the database has only 9 candidate rows"):
        posegeo.knn(two_bone, db, k=100_000_000)
    with pytest.raises(ValueError, match="k = 100000000 but the database has only 10 candidate rows"):
        posegeo.knn(two_bone, db, db, k=100_000_000)
