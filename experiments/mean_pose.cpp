// Experiment 5 (fig. 1b): the mean pose of a jumping-jacks trial. The Euclidean
// mean of joint positions leaves the set of poses a body can take (bones change
// length); the intrinsic mean under geodesic-approx is a pose F(θ*), so it keeps
// every bone length exactly.
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "posegeo/dataset/frame_selection.hpp"
#include "experiments.hpp"
#include "mean_pose.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"

namespace posegeo::experiments {

double geodesic_approx_with_gradient(const Skeleton& s, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                     int segments, Eigen::VectorXd* grad) {
  const Eigen::Index rows = 3 * s.points();
  Eigen::MatrixXd J_prev(rows, s.dofs), J(rows, s.dofs);
  Eigen::VectorXd F_prev(rows), F(rows);
  if (grad) {
    grad->setZero(s.dofs);
    jacobian(s, a, J_prev, &F_prev);
  } else {
    forward_kinematics(s, a, F_prev);
  }
  double d = 0;
  for (int n = 1; n <= segments; ++n) {
    const Eigen::VectorXd theta = a + (static_cast<double>(n) / segments) * (b - a);
    // The last point does not depend on a: its Jacobian is never needed.
    if (grad && n < segments) jacobian(s, theta, J, &F);
    else forward_kinematics(s, theta, F);
    const Eigen::VectorXd step = F_prev - F;
    const double len = step.norm();
    d += len;
    if (grad && len > 0) {
      const Eigen::VectorXd u = step / len;
      *grad += (1.0 - (n - 1.0) / segments) * (J_prev.transpose() * u);
      if (n < segments) *grad -= (1.0 - static_cast<double>(n) / segments) * (J.transpose() * u);
    }
    std::swap(F_prev, F);
    if (grad) std::swap(J_prev, J);
  }
  return d;
}

namespace {

// f(θ) = Σᵢ d(θ, θᵢ)² and its gradient, for Ceres' line-search solver. The frames
// are spread over threads; the sums run in frame order (same bits for any count).
class MeanObjective final : public ceres::FirstOrderFunction {
 public:
  MeanObjective(const Skeleton& s, const RowMatrixXd& thetas, int segments, int threads)
      : s_(s), thetas_(thetas), segments_(segments), threads_(threads),
        dist_(thetas.rows()), grads_(thetas.rows()) {}
  int NumParameters() const override { return s_.dofs; }
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(x, s_.dofs);
    const int n = static_cast<int>(thetas_.rows());
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i)
      dist_[i] = geodesic_approx_with_gradient(s_, theta, thetas_.row(i).transpose(), segments_,
                                               gradient ? &grads_[i] : nullptr);
    double f = 0;
    for (int i = 0; i < n; ++i) f += dist_[i] * dist_[i];
    *cost = f;
    if (gradient) {
      Eigen::Map<Eigen::VectorXd> g(gradient, s_.dofs);
      g.setZero();
      for (int i = 0; i < n; ++i) g += 2 * dist_[i] * grads_[i];
    }
    return std::isfinite(f);
  }

 private:
  const Skeleton& s_;
  const RowMatrixXd& thetas_;
  int segments_, threads_;
  mutable std::vector<double> dist_;
  mutable std::vector<Eigen::VectorXd> grads_;
};

}  // namespace

IntrinsicMean intrinsic_mean(const Skeleton& s, const RowMatrixXd& thetas, int segments, int max_iterations,
                             int threads) {
  IntrinsicMean out;
  out.theta = thetas.colwise().mean().transpose();
  ceres::GradientProblem problem(new MeanObjective(s, thetas, segments, threads));
  ceres::GradientProblemSolver::Options o;
  o.line_search_direction_type = ceres::BFGS;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-10;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(o, problem, out.theta.data(), &summary);
  out.start_objective = summary.initial_cost;
  out.objective = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;  // entry 0 is the start
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
  return out;
}

std::vector<double> bone_length_errors(const Skeleton& s, const Eigen::VectorXd& F) {
  std::vector<double> err;
  for (int b = 0; b < s.num_bones(); ++b) {
    const Bone& bone = s.bones[b];
    if (!(bone.length > 0)) continue;
    const int parent_joint = bone.parent + 1;  // −1 (the root) is joint 0
    const double truth = bone.length * bone.direction.norm();
    const double len = (F.segment<3>(3 * (b + 1)) - F.segment<3>(3 * parent_joint)).norm();
    err.push_back(std::abs(len - truth) / truth);
  }
  return err;
}

namespace {

bool mentions_jumping_jacks(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text.find("jumping jack") != std::string::npos;
}

nlohmann::json joints_json(const Eigen::VectorXd& F) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index j = 0; j < F.size() / 3; ++j) a.push_back({F[3 * j], F[3 * j + 1], F[3 * j + 2]});
  return a;
}

nlohmann::json error_summary(const Skeleton& s, const std::vector<double>& e) {
  std::vector<int> bones;
  for (int b = 0; b < s.num_bones(); ++b)
    if (s.bones[b].length > 0) bones.push_back(b);
  const auto worst = std::max_element(e.begin(), e.end()) - e.begin();
  return {{"max_relative_bone_error", e[worst]},
          {"mean_relative_bone_error", mean(e)},
          {"worst_bone", s.bones[bones[worst]].name}};
}

}  // namespace

nlohmann::json run_mean_pose(Context& ctx) {
  DataSet& data = *ctx.data;
  std::vector<int> rows;
  for (int r : rows_with_label(data.manifest(), "exercise"))
    if (mentions_jumping_jacks(data.entry(r).description)) rows.push_back(r);
  if (rows.empty()) return skipped("needs a jumping-jacks trial (label exercise)");
  std::mt19937 rng = make_stream(ctx.options.seed, kMeanPoseStream);
  const int row = rows[uniform_below(rng, static_cast<std::uint32_t>(rows.size()))];
  data.load({row}, ctx.threads);
  const Motion& m = data.motion(row);
  const Skeleton& s = data.skeleton_of(row);

  // The CMU jumping-jacks trials start with the jumping jacks (their descriptions
  // list them first, and the arm swing shows them in the first 4 s); later parts
  // are other exercises, so only the first 4 s are used.
  const double window_s = 4.0;
  const int end = std::min(m.frames(), static_cast<int>(std::lround(window_s * m.fps)));
  const double fps = ctx.options.quick ? 6.0 : 12.0;
  FrameSelection first_seconds;
  first_seconds.end = end;
  first_seconds.fps = fps;
  const std::vector<int> idx = first_seconds.apply(m.frames(), m.fps, data.entry(row).file);
  if (idx.size() < 2) return skipped(data.entry(row).trial + " has fewer than 2 frames in its first 4 s");
  RowMatrixXd thetas(static_cast<Eigen::Index>(idx.size()), m.dofs());
  for (std::size_t i = 0; i < idx.size(); ++i) thetas.row(i) = m.theta.row(idx[i]);

  const int n = static_cast<int>(idx.size());
  const Eigen::Index rows_F = 3 * s.points();
  Eigen::VectorXd euclid = Eigen::VectorXd::Zero(rows_F);
  std::vector<Eigen::VectorXd> F(n);
  for (int i = 0; i < n; ++i) {
    F[i] = forward_kinematics(s, thetas.row(i).transpose());
    euclid += F[i];
  }
  euclid /= n;
  const Eigen::VectorXd angle_mean = thetas.colwise().mean().transpose();
  const IntrinsicMean im = intrinsic_mean(s, thetas, 10, ctx.options.quick ? 100 : 500, ctx.threads);
  const Eigen::VectorXd F_intrinsic = forward_kinematics(s, im.theta);
  const Eigen::VectorXd F_angle = forward_kinematics(s, angle_mean);

  auto sum_sq = [&](const Eigen::VectorXd& p) {
    double q = 0;
    for (const auto& f : F) q += (f - p).squaredNorm();
    return q;
  };
  const double rms_gap = std::sqrt((euclid - F_intrinsic).squaredNorm() / s.points());

  nlohmann::json out = {
      {"trial", data.entry(row).trial},
      {"trials", {data.entry(row).trial}},
      {"window_seconds", window_s},
      {"fps", fps},
      {"frames", n},
      {"frame_indices", idx},
      {"method", "minimise sum_i d(theta, theta_i)^2, d = geodesic-approx (N = 10), closed-form gradient, "
                 "BFGS line search (Ceres GradientProblemSolver), from the mean of the angles"},
      {"solver_message", im.message},
      {"iterations", im.iterations},
      {"converged", im.converged},
      {"objective_angle_mean", im.start_objective},
      {"objective_intrinsic_mean", im.objective},
      {"position_sum_sq_euclidean_mean", sum_sq(euclid)},
      {"position_sum_sq_intrinsic_mean", sum_sq(F_intrinsic)},
      {"rms_joint_gap_euclidean_vs_intrinsic", rms_gap},
      {"euclidean_mean", error_summary(s, bone_length_errors(s, euclid))},
      {"intrinsic_mean", error_summary(s, bone_length_errors(s, F_intrinsic))},
      {"angle_mean", error_summary(s, bone_length_errors(s, F_angle))}};

  nlohmann::json edges = nlohmann::json::array();
  for (int b = 0; b < s.num_bones(); ++b) edges.push_back({s.bones[b].parent + 1, b + 1});
  nlohmann::json samples = nlohmann::json::array();
  for (int k = 0; k < 8; ++k) samples.push_back(joints_json(F[static_cast<std::size_t>(k) * (n - 1) / 7]));
  write_figure_data(ctx, "fig1b.json",
                    {{"trial", data.entry(row).trial},
                     {"edges", edges},
                     {"euclidean_mean", joints_json(euclid)},
                     {"intrinsic_mean", joints_json(F_intrinsic)},
                     {"samples", samples},
                     {"euclidean_max_error", out["euclidean_mean"]["max_relative_bone_error"]},
                     {"intrinsic_max_error", out["intrinsic_mean"]["max_relative_bone_error"]}});
  return out;
}

}  // namespace posegeo::experiments
