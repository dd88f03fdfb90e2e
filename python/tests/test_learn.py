"""MDS, 1-NN, medoid-shift, silhouette, cluster accuracy and Mann–Whitney U
against numpy, scipy and scikit-learn."""

import numpy as np
import pytest
import scipy.optimize
import scipy.stats
import sklearn.metrics

import posegeo


def euclidean(X):
    return np.sqrt(np.maximum(((X[:, None, :] - X[None, :, :]) ** 2).sum(-1), 0))


def numpy_mds(D, dims):
    n = len(D)
    J = np.eye(n) - np.ones((n, n)) / n
    B = -0.5 * J @ (D * D) @ J
    w, V = np.linalg.eigh(B)
    order = np.argsort(w)[::-1]
    w, V = w[order], V[:, order]
    # posegeo's sign convention: each eigenvector's entry of largest |.| is positive.
    for k in range(dims):
        if V[np.argmax(np.abs(V[:, k])), k] < 0:
            V[:, k] *= -1
    share = w[0] / w[w > 0].sum()
    return V[:, :dims] * np.sqrt(np.maximum(w[:dims], 0)), w[:dims], share


@pytest.fixture(scope="module")
def walk_matrix(run16):
    return posegeo.pairwise(run16.skeleton, run16.motion.theta[::5])


def test_mds_euclidean(rng):
    X = rng.normal(size=(40, 3)) * [5, 2, 0.5]
    D = euclidean(X)
    r = posegeo.classical_mds(D, dims=3)
    coords, eig, share = r  # unpacks like a tuple
    assert coords is r.coordinates and share == r.first_component_share
    c, w, s = numpy_mds(D, 3)
    np.testing.assert_allclose(eig, w, rtol=1e-9)
    np.testing.assert_allclose(coords, c, atol=1e-8)
    assert share == pytest.approx(s, rel=1e-9)
    # A Euclidean configuration is recovered up to a rigid motion: same distances.
    np.testing.assert_allclose(euclidean(coords), D, atol=1e-8)
    assert posegeo.first_component_share(D) == pytest.approx(s, rel=1e-12)


def test_mds_pose_matrix(walk_matrix):
    D = walk_matrix
    r = posegeo.classical_mds(D)
    c, w, s = numpy_mds(D, 2)
    assert r.coordinates.shape == (len(D), 2)
    np.testing.assert_allclose(r.eigenvalues, w, rtol=1e-9)
    np.testing.assert_allclose(r.coordinates, c, atol=1e-7 * np.abs(c).max())
    assert r.first_component_share == pytest.approx(s, rel=1e-9)
    with pytest.raises(ValueError, match=r"D: expected a square array of shape \(n, n\), got shape \(2, 3\)"):
        posegeo.classical_mds(np.zeros((2, 3)))


def test_nearest_neighbours(walk_matrix, rng):
    D = walk_matrix
    n = len(D)
    queries = list(range(0, n, 3))
    refs = [i for i in range(n) if i % 3]
    nn = posegeo.nearest_neighbours(D, queries, refs)
    assert nn.dtype == np.int64
    refs_a = np.array(refs)
    expected = [refs_a[np.argmin(D[q, refs_a])] for q in queries]
    assert nn.tolist() == expected
    # Ties go to the smaller index; numpy integer arrays work as index lists.
    T = np.ones((4, 4)) - np.eye(4)
    assert posegeo.nearest_neighbours(T, np.array([0]), np.array([3, 1, 2])).tolist() == [1]
    with pytest.raises(ValueError):
        posegeo.nearest_neighbours(T, [0], [7])


def numpy_medoid_shift(D, h):
    W = np.exp(-(D**2) / (2 * h * h))
    S = (D**2) @ W
    m = np.argmin(S, axis=0)
    modes = []
    for i in range(len(D)):
        p = i
        while m[p] != p:
            p = m[p]
        modes.append(p)
    first = {}
    labels = [first.setdefault(p, len(first)) for p in modes]
    return np.array(labels), list(first)


def test_medoid_shift(rng):
    centres = np.array([[0, 0], [10, 0], [0, 10]])
    X = np.vstack([c + rng.normal(size=(15, 2)) for c in centres])
    group = np.repeat([0, 1, 2], 15)
    D = euclidean(X)
    for h in [0.5, 2.0, 3.0, 4.0, 50.0]:
        labels, modes = posegeo.medoid_shift(D, h, return_modes=True)
        e_labels, e_modes = numpy_medoid_shift(D, h)
        np.testing.assert_array_equal(labels, e_labels)
        assert modes.tolist() == e_modes
        np.testing.assert_array_equal(posegeo.medoid_shift(D, h), labels)
    # At a bandwidth near the blobs' spread, the clusters are the three blobs.
    labels = posegeo.medoid_shift(D, 3.0)
    assert len(set(labels)) == 3
    assert all(len(set(labels[group == g])) == 1 for g in range(3))
    with pytest.raises(ValueError):
        posegeo.medoid_shift(D, 0.0)


def test_bandwidth_for_clusters(walk_matrix):
    D = walk_matrix
    for k in [1, 2, 3]:
        r = posegeo.bandwidth_for_clusters(D, k)
        assert r is not None and r.clusters == k and len(set(r.labels.tolist())) == k
        np.testing.assert_array_equal(posegeo.medoid_shift(D, r.bandwidth), r.labels)
        assert r.modes.shape == (k,) and r.steps >= 0
    assert posegeo.bandwidth_for_clusters(D, len(D) + 1) is None


def test_silhouette(walk_matrix, rng):
    D = walk_matrix
    labels = np.arange(len(D)) * 3 // len(D)
    assert posegeo.silhouette_score(D, labels) == pytest.approx(
        sklearn.metrics.silhouette_score(D, labels, metric="precomputed"), rel=1e-12)
    labels = rng.integers(0, 4, len(D))
    assert posegeo.silhouette_score(D, labels.tolist()) == pytest.approx(
        sklearn.metrics.silhouette_score(D, labels, metric="precomputed"), rel=1e-12)
    with pytest.raises(ValueError):
        posegeo.silhouette_score(D, [0, 1])


def test_cluster_accuracy(rng):
    for _ in range(5):
        classes = rng.integers(0, 3, 50)
        clusters = rng.integers(0, 4, 50)
        C = np.zeros((4, 3))
        np.add.at(C, (clusters, classes), 1)
        r, c = scipy.optimize.linear_sum_assignment(C, maximize=True)
        assert posegeo.cluster_accuracy(clusters.tolist(), classes.tolist()) == pytest.approx(C[r, c].sum() / 50)
    assert posegeo.cluster_accuracy([5, 5, 7, 7], [0, 0, 1, 1]) == 1.0
    with pytest.raises(ValueError):
        posegeo.cluster_accuracy([0, 1], [0])


def test_mann_whitney(rng):
    # Small samples without ties: exact p.
    x, y = rng.normal(size=6), rng.normal(size=7) + 1
    r = posegeo.mann_whitney_u(x, y)
    s = scipy.stats.mannwhitneyu(x, y, alternative="two-sided", method="auto")
    assert r.exact
    assert r.u == s.statistic and r.p == pytest.approx(s.pvalue, rel=1e-10)
    # Larger samples with ties: normal approximation with continuity correction.
    x, y = rng.integers(0, 10, 40).astype(float), rng.integers(2, 12, 30).astype(float)
    u, z, p, exact = posegeo.mann_whitney_u(x.tolist(), y)
    s = scipy.stats.mannwhitneyu(x, y, alternative="two-sided", method="auto")
    assert not exact
    assert u == s.statistic and p == pytest.approx(s.pvalue, rel=1e-10)
    assert p == pytest.approx(2 * scipy.stats.norm.sf(abs(z)), rel=1e-10)
    with pytest.raises(ValueError):
        posegeo.mann_whitney_u([], [1.0])
