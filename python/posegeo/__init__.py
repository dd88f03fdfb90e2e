"""posegeo: spatial measures between human poses.

After Hauberg & Pedersen, "Spatial measures between human poses" (AMDO 2012):
forward kinematics F(θ) of an ASF skeleton, its Jacobian and metric tensor, the
pose measures (angle, position, spheres, geodesic-approx, geodesic), fast
distance matrices, and the tools of the paper's experiments (classical MDS,
1-NN, medoid-shift, silhouette, Mann–Whitney U).

Poses θ are float64 numpy arrays in radians (CMU: 56 numbers); positions are in
the ASF length unit. Errors in files raise :class:`FormatError` (``str`` is
``"FILE:LINE: message"``, as the ``posegeo`` command prints it); bad arguments
raise ValueError.

Quick start::

    import posegeo
    data = posegeo.find_data_dir()
    skel = posegeo.load_asf(f"{data}/subjects/16/16.asf")
    walk = posegeo.load_amc(f"{data}/subjects/16/16_35.amc.gz", skel)
    D = posegeo.pairwise(skel, walk.theta[::10])   # 12 Hz, geodesic-approx
    mds = posegeo.classical_mds(D, dims=2)

    # Any format, one reference model, the CLI's frame rules:
    rows = posegeo.load([f"{data}/subjects/16/16_35.amc.gz", f"{data}/subjects/02/02_01.amc.gz"], fps=12)
    D = posegeo.pairwise(rows.skeleton, rows.theta)
"""

from ._posegeo import (
    BandwidthSearch,
    BvhMotion,
    FormatError,
    MannWhitneyResult,
    MdsResult,
    Motion,
    PoseSet,
    Skeleton,
    __version__,
    bandwidth_for_clusters,
    classical_mds,
    cluster_accuracy,
    cross,
    curve_energy,
    curve_length,
    distance,
    distances,
    find_data_dir,
    first_component_share,
    geodesic,
    knn,
    load,
    load_amc,
    load_asf,
    load_bvh,
    load_model,
    load_motion,
    load_rows,
    mann_whitney_u,
    medoid_shift,
    metrics,
    nearest_neighbours,
    pairwise,
    parse_amc,
    parse_asf,
    parse_bvh,
    read_manifest,
    read_npy,
    retarget,
    silhouette_score,
    straight_line,
    to_bvh,
    view,
    write_amc,
    write_bvh,
    write_npy,
)

__all__ = [
    "BandwidthSearch",
    "BvhMotion",
    "FormatError",
    "MannWhitneyResult",
    "MdsResult",
    "Motion",
    "PoseSet",
    "Skeleton",
    "__version__",
    "bandwidth_for_clusters",
    "classical_mds",
    "cluster_accuracy",
    "cross",
    "curve_energy",
    "curve_length",
    "distance",
    "distances",
    "find_data_dir",
    "first_component_share",
    "geodesic",
    "knn",
    "knn_graph",
    "load",
    "load_amc",
    "load_asf",
    "load_bvh",
    "load_model",
    "load_motion",
    "load_rows",
    "mann_whitney_u",
    "medoid_shift",
    "metrics",
    "nearest_neighbours",
    "pairwise",
    "parse_amc",
    "parse_asf",
    "parse_bvh",
    "read_manifest",
    "read_npy",
    "retarget",
    "silhouette_score",
    "straight_line",
    "to_bvh",
    "view",
    "write_amc",
    "write_bvh",
    "write_npy",
]


def knn_graph(skeleton, thetas, k=10, metric="geodesic-approx", mode="distance", **options):
    """The exact k-NN graph of the rows of `thetas` as a ``scipy.sparse.csr_matrix``.

    Row i holds its k nearest other rows (:func:`knn` without queries; `options`
    are knn's: segments, limits, groups, frames, window, threads, progress) in
    ascending distance, zeros stored explicitly, so scikit-learn takes it as a
    precomputed neighbourhood graph: ``Isomap(metric="precomputed")``,
    ``DBSCAN(metric="precomputed")``, ``SpectralClustering(affinity=
    "precomputed_nearest_neighbors")``; they count a sample as its own neighbour,
    so give them n_neighbors <= k - 1. mode="connectivity" stores ones instead.
    """
    import numpy as np
    from scipy.sparse import csr_matrix

    if mode not in ("distance", "connectivity"):
        raise ValueError(f"mode must be 'distance' or 'connectivity', not {mode!r}")
    indices, distances = knn(skeleton, thetas, k=k, metric=metric, **options)
    n = indices.shape[0]
    data = distances.ravel() if mode == "distance" else np.ones(indices.size)
    indptr = np.arange(0, n * k + 1, k, dtype=np.int64)
    return csr_matrix((data, indices.ravel(), indptr), shape=(n, n))
