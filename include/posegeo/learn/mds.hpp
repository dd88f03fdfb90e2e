#pragma once
// Classical (Torgerson) multidimensional scaling of a precomputed distance matrix.
//
// B = −½·J·D²·J with J = I − 11ᵀ/n (the double-centred squared distances). For a Euclidean D,
// B is the Gram matrix of the centred configuration and its top eigenpairs give the embedding;
// for a non-Euclidean D, B also has negative eigenvalues (they get no coordinates).
//
// Solvers. The top `dims` eigenpairs come from Spectra's Lanczos solver (SymEigsSolver, run on
// B + μI, μ = 2‖B‖_F, so its convergence test is relative to the scale of B and not of each
// eigenvalue, which lets eigenvalues near 0 converge) when Spectra is available and
// n > 64 and dims < n/2; otherwise (or if Lanczos does not converge) from Eigen's dense
// SelfAdjointEigenSolver. Sign convention: the entry of largest |.| of each eigenvector is
// positive (the first such entry on ties), so results do not depend on the solver's signs.
//
// first_component_share = λ1 / Σ_{λᵢ>0} λᵢ over ALL eigenvalues of B:
//  * n ≤ kMdsDenseShareLimit: exact, all eigenvalues from a dense values-only eigensolve
//    (O(n³)).
//  * larger n (Spectra only): Σλ⁺ = trace(B) − Σλ⁻. The 8 most negative eigenvalues are found
//    with Lanczos (on B + μI, as above); if the least negative of them is > −1e-13·μ, every
//    eigenvalue not found lies in (−1e-13·μ, ∞), so the sum misses at most n·1e-13·μ (about
//    the rounding error of a dense solve). That is the case for near-Euclidean D (B has only
//    rounding-level negative eigenvalues). Otherwise (significant negative eigenvalues, or
//    Lanczos fails) the dense values-only solve is used (times: bench/README.md).
// If B has no positive eigenvalue (all distances 0, or n = 1) the share is 0.
//
// D must be square with finite entries; it is used through ½(D∘D + (D∘D)ᵀ), i.e. as if
// symmetric. Deterministic and single-threaded (same bits for any thread count).
#include <Eigen/Dense>

namespace posegeo {

// Largest n for which first_component_share uses the exact dense eigensolve.
inline constexpr int kMdsDenseShareLimit = 1000;

struct MdsResult {
  Eigen::MatrixXd coordinates;   // n × dims: eigvec_i · sqrt(max(λ_i, 0))
  Eigen::VectorXd eigenvalues;   // top `dims` eigenvalues of B, descending (may be negative)
  double first_component_share;  // λ1 / Σ of all positive eigenvalues of B
};

// Throws std::invalid_argument when D is not square, is empty, has a non-finite entry, or
// dims is not in [1, n].
MdsResult classical_mds(const Eigen::MatrixXd& D, int dims = 2);

// The same number as classical_mds(D).first_component_share, without the eigenvectors.
double first_component_share(const Eigen::MatrixXd& D);

// B = −½·J·(D∘D)·J as used above (exactly symmetric); exposed for tests and callers that
// need the spectrum.
Eigen::MatrixXd double_centred_gram(const Eigen::MatrixXd& D);

}  // namespace posegeo
