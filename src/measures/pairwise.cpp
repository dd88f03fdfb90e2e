// Distance matrices (pairwise.hpp): argument checks, then one kernel per measure
// (pairwise_kernels.hpp).
#include "posegeo/measures/pairwise.hpp"
#include "posegeo/measures/metric_table.hpp"

#include <cmath>
#include <string>

#include "measure_checks.hpp"
#include "pairwise_kernels.hpp"
#include "line_kernel.hpp"
#include "pairwise_scratch.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {


void check_options(const PairwiseOptions& o) {
  if (o.threads < 0) throw UsageError("threads must be ≥ 0 (0 = all cores), not " + std::to_string(o.threads));
  if (metric_definition(o.metric).uses_segments) detail::check_segments(o.segments);
}

void check_out(const Eigen::Ref<Eigen::MatrixXd>& out, Eigen::Index rows, Eigen::Index cols) {
  if (out.rows() != rows || out.cols() != cols)
    throw UsageError("the output matrix is " + std::to_string(out.rows()) + " × " + std::to_string(out.cols()) +
                     ", expected " + std::to_string(rows) + " × " + std::to_string(cols));
}

// b == nullptr: the symmetric matrix over a.
void compute(const Skeleton& s, const detail::Rows& a, const detail::Rows* b, Eigen::Ref<Eigen::MatrixXd> out,
             const PairwiseOptions& o) {
  detail::KernelRun run;
  run.out = {out.data(), out.outerStride()};
  run.threads = detail::resolve_threads(o.threads);
  run.progress = o.progress;
  switch (o.metric) {
    case Metric::Angle: detail::euclidean_distances(a, b, run); return;
    case Metric::Position: {
      // F of every pose, once (in reused scratch memory).
      const int m = 3 * s.points();
      detail::ScratchBuffer fa(a.rows() * m), fb(b ? b->rows() * m : 0);
      Eigen::Map<RowMatrixXd> Fa(fa.data(), a.rows(), m), Fb(fb.data(), b ? b->rows() : 0, m);
      forward_kinematics_batch(s, a, Fa);
      if (b) forward_kinematics_batch(s, *b, Fb);
      const detail::Rows ra(Fa), rb(Fb);
      return detail::euclidean_distances(ra, b ? &rb : nullptr, run);
    }
    case Metric::Spheres: detail::spheres_distances(s, a, b, run); return;
    case Metric::GeodesicApprox: detail::line_distances(s, a, b, o.segments, run); return;
    case Metric::Geodesic: {
      GeodesicOptions g = o.geodesic;
      g.segments = o.segments;
      g.limits = o.limits;
      detail::geodesic_distances(s, a, b, g, {o.geodesic_warm_start, o.geodesic_status_counts}, run);
      return;
    }
    default:  // a registered measure: its pair function on every pair
      detail::pair_function_distances(s, a, b, metric_definition(o.metric), o, run);
      return;
  }
}

}  // namespace

void pairwise_distances_into(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas,
                             Eigen::Ref<Eigen::MatrixXd> out, const PairwiseOptions& options) {
  check_options(options);
  detail::check_poses(s, thetas, "poses");
  check_out(out, thetas.rows(), thetas.rows());
  compute(s, thetas, nullptr, out, options);
}

void cross_distances_into(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& a,
                          const Eigen::Ref<const RowMatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> out,
                          const PairwiseOptions& options) {
  check_options(options);
  detail::check_poses(s, a, "poses a");
  detail::check_poses(s, b, "poses b");
  check_out(out, a.rows(), b.rows());
  compute(s, a, &b, out, options);
}

struct PairDistances::Impl {
  const Skeleton& s;
  detail::Rows a, b;
  PairwiseOptions o;
  std::shared_ptr<const detail::LinePairTables> line;  // geodesic-approx
};

PairDistances::PairDistances(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& a,
                             const Eigen::Ref<const RowMatrixXd>& b, const PairwiseOptions& options)
    : impl_(new Impl{s, a, b, options, nullptr}) {
  check_options(options);
  // A pair's value would depend on the pairs evaluated before it.
  if (options.geodesic_warm_start && options.metric == Metric::Geodesic)
    throw UsageError("PairDistances: geodesic_warm_start is for whole matrices only");
  detail::check_poses(s, a, "poses a");
  detail::check_poses(s, b, "poses b");
  impl_->o.threads = 1;
  impl_->o.geodesic_status_counts = nullptr;
  impl_->o.progress = {};
  if (options.metric == Metric::GeodesicApprox) impl_->line = detail::make_line_pair_tables(s, a, b);
}

PairDistances::PairDistances(const PairDistances& base, const Eigen::Ref<const RowMatrixXd>& b)
    : impl_(new Impl{base.impl_->s, base.impl_->a, b, base.impl_->o, nullptr}) {
  detail::check_poses(impl_->s, b, "poses b");
  if (impl_->a.cols() != b.cols()) throw UsageError("PairDistances: a and b have different widths");
  if (base.impl_->line) impl_->line = detail::make_line_pair_tables(*base.impl_->line, b);
}

PairDistances::~PairDistances() = default;

void PairDistances::evaluate(const std::int64_t* rows, std::size_t m, std::int64_t col, double* out,
                             std::map<std::string, long>* status_counts) const {
  const Impl& p = *impl_;
  if (col < 0 || col >= p.b.rows()) throw UsageError("PairDistances: column " + std::to_string(col) + " out of range");
  for (std::size_t i = 0; i < m; ++i)
    if (rows[i] < 0 || rows[i] >= p.a.rows())
      throw UsageError("PairDistances: row " + std::to_string(rows[i]) + " out of range");
  if (m == 0) return;
  if (p.line) return detail::line_pair_distances(*p.line, rows, m, col, p.o.segments, out);
  // The other measures: the matrix code on the gathered rows (their per-call
  // set-up is small beside the measure, or, for the geodesic, nothing).
  RowMatrixXd ga(static_cast<Eigen::Index>(m), p.a.cols());
  for (std::size_t i = 0; i < m; ++i) ga.row(static_cast<Eigen::Index>(i)) = p.a.row(rows[i]);
  Eigen::MatrixXd d(static_cast<Eigen::Index>(m), 1);
  const detail::Rows one(p.b.middleRows(col, 1));
  if (status_counts && p.o.metric == Metric::Geodesic) {
    PairwiseOptions o = p.o;
    o.geodesic_status_counts = status_counts;
    compute(p.s, ga, &one, d, o);
  } else {
    compute(p.s, ga, &one, d, p.o);
  }
  for (std::size_t i = 0; i < m; ++i) out[i] = d(static_cast<Eigen::Index>(i), 0);
}

Eigen::MatrixXd pairwise_distances(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas,
                                   const PairwiseOptions& options) {
  Eigen::MatrixXd out(thetas.rows(), thetas.rows());
  pairwise_distances_into(s, thetas, out, options);
  return out;
}

Eigen::MatrixXd cross_distances(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& a,
                                const Eigen::Ref<const RowMatrixXd>& b, const PairwiseOptions& options) {
  Eigen::MatrixXd out(a.rows(), b.rows());
  cross_distances_into(s, a, b, out, options);
  return out;
}

}  // namespace posegeo
