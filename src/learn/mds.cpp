#include "posegeo/learn/mds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#ifdef POSEGEO_HAVE_SPECTRA
#include <Spectra/SymEigsSolver.h>
#endif

namespace posegeo {
namespace {

void check_distance_matrix(const Eigen::MatrixXd& D) {
  if (D.rows() != D.cols())
    throw std::invalid_argument("mds: distance matrix is " + std::to_string(D.rows()) +
                                "x" + std::to_string(D.cols()) + ", not square");
  if (D.rows() == 0) throw std::invalid_argument("mds: empty distance matrix");
  if (!D.allFinite()) throw std::invalid_argument("mds: non-finite distance");
}

// Deterministic sign: the entry of largest magnitude (first on ties) is made positive.
void fix_signs(Eigen::MatrixXd& V) {
  for (Eigen::Index c = 0; c < V.cols(); ++c) {
    Eigen::Index best = 0;
    for (Eigen::Index r = 1; r < V.rows(); ++r)
      if (std::abs(V(r, c)) > std::abs(V(best, c))) best = r;
    if (V(best, c) < 0) V.col(c) = -V.col(c);
  }
}

// ‖B‖_F by a plain loop (Eigen's AVX-512 reduction trips a GCC 12 -Wmaybe-uninitialized).
double frobenius(const Eigen::MatrixXd& B) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < B.size(); ++i) s += B.data()[i] * B.data()[i];
  return std::sqrt(s);
}

// λ1 / Σλ⁺ from a full spectrum (any order).
double share_from_spectrum(const Eigen::VectorXd& lambda) {
  Eigen::VectorXd sorted = lambda;
  std::sort(sorted.data(), sorted.data() + sorted.size(), std::greater<double>());
  double positive = 0.0;
  for (double l : sorted)
    if (l > 0) positive += l;
  return positive > 0 ? sorted[0] / positive : 0.0;
}

double dense_share(const Eigen::MatrixXd& B) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) throw std::runtime_error("mds: eigensolver failed");
  return share_from_spectrum(es.eigenvalues());
}

#ifdef POSEGEO_HAVE_SPECTRA
// x -> (B + μI)·x. With μ = 2‖B‖_F every eigenvalue θ of the shifted matrix lies in
// [μ/2, 3μ/2], so Spectra's test (residual < tol·|θ|) is a tolerance relative to ‖B‖ for every
// eigenvalue, including those of B near 0 (which would otherwise never "converge").
struct ShiftedGramOp {
  using Scalar = double;
  const Eigen::MatrixXd& B;
  double mu;
  Eigen::Index rows() const { return B.rows(); }
  Eigen::Index cols() const { return B.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, B.cols());
    Eigen::Map<Eigen::VectorXd> y(y_out, B.rows());
    y.noalias() = B * x;
    y += mu * x;
  }
};

// The k eigenpairs at one end of the spectrum of B (values sorted descending for the top,
// ascending for the bottom). False when Lanczos does not converge within `restarts`.
bool lanczos(const Eigen::MatrixXd& B, double mu, int k, bool top, Eigen::VectorXd& values,
             Eigen::MatrixXd* vectors, int restarts = 1000) {
  const auto n = static_cast<int>(B.rows());
  ShiftedGramOp op{B, mu};
  const int ncv = std::min(n, std::max(2 * k + 1, k + 20));
  Spectra::SymEigsSolver<ShiftedGramOp> solver(op, k, ncv);
  solver.init();
  const auto rule = top ? Spectra::SortRule::LargestAlge : Spectra::SortRule::SmallestAlge;
  solver.compute(rule, restarts, 1e-12, rule);
  if (solver.info() != Spectra::CompInfo::Successful) return false;
  values = solver.eigenvalues().array() - mu;
  if (vectors) *vectors = solver.eigenvectors();
  return true;
}

// Σλ⁺ = trace(B) − Σλ⁻ from the kShareBatch most negative eigenvalues, valid when the least
// negative of them is > −1e-13·μ (see the header). False -> use the dense solve. The restart
// cap keeps a failed try cheap: a spectrum whose bottom is a continuum of significant negative
// eigenvalues converges slowly and goes to the dense solve anyway.
constexpr int kShareBatch = 8;
bool lanczos_share(const Eigen::MatrixXd& B, double mu, double& share) {
  if (B.rows() < 4 * kShareBatch) return false;
  Eigen::VectorXd top, bottom;
  if (!lanczos(B, mu, 1, true, top, nullptr)) return false;
  if (!lanczos(B, mu, kShareBatch, false, bottom, nullptr, 30)) return false;
  if (!(bottom[kShareBatch - 1] > -1e-13 * mu)) return false;
  double negative = 0.0;
  for (int i = kShareBatch - 1; i >= 0; --i)  // smallest magnitudes first
    if (bottom[i] < 0) negative += bottom[i];
  const double positive = B.trace() - negative;
  share = positive > 0 && top[0] > 0 ? top[0] / positive : 0.0;
  return true;
}
#endif

double share_of_gram(const Eigen::MatrixXd& B) {
#ifdef POSEGEO_HAVE_SPECTRA
  if (B.rows() > kMdsDenseShareLimit) {
    const double mu = 2.0 * frobenius(B);
    double share = 0.0;
    if (mu > 0 && lanczos_share(B, mu, share)) return share;
  }
#endif
  return dense_share(B);
}

}  // namespace

Eigen::MatrixXd double_centred_gram(const Eigen::MatrixXd& D) {
  check_distance_matrix(D);
  const Eigen::Index n = D.rows();
  const Eigen::MatrixXd D2 = D.cwiseAbs2();
  // ½(a + b) of the two triangles: exact for a symmetric D, and B comes out exactly symmetric.
  Eigen::MatrixXd S = 0.5 * (D2 + D2.transpose());
  const Eigen::VectorXd mean = S.rowwise().mean();
  const double grand = mean.mean();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) S(i, j) = -0.5 * (S(i, j) - (mean[i] + mean[j]) + grand);
  return S;
}

MdsResult classical_mds(const Eigen::MatrixXd& D, int dims) {
  check_distance_matrix(D);
  const auto n = static_cast<int>(D.rows());
  if (dims < 1 || dims > n)
    throw std::invalid_argument("classical_mds: dims " + std::to_string(dims) +
                                " not in [1, " + std::to_string(n) + "]");
  const Eigen::MatrixXd B = double_centred_gram(D);

  MdsResult result;
  Eigen::MatrixXd vectors;
  bool done = false;
#ifdef POSEGEO_HAVE_SPECTRA
  if (n > 64 && 2 * dims < n) {
    const double mu = 2.0 * frobenius(B);
    done = mu > 0 && lanczos(B, mu, dims, true, result.eigenvalues, &vectors);
  }
#endif
  if (!done) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B);
    if (es.info() != Eigen::Success) throw std::runtime_error("mds: eigensolver failed");
    // Eigen sorts ascending: take the last `dims`, largest first.
    result.eigenvalues.resize(dims);
    vectors.resize(n, dims);
    for (int c = 0; c < dims; ++c) {
      result.eigenvalues[c] = es.eigenvalues()[n - 1 - c];
      vectors.col(c) = es.eigenvectors().col(n - 1 - c);
    }
  }
  fix_signs(vectors);
  result.coordinates.resize(n, dims);
  for (int c = 0; c < dims; ++c)
    result.coordinates.col(c) = vectors.col(c) * std::sqrt(std::max(result.eigenvalues[c], 0.0));
  result.first_component_share = share_of_gram(B);
  return result;
}

double first_component_share(const Eigen::MatrixXd& D) {
  return share_of_gram(double_centred_gram(D));
}

}  // namespace posegeo
