// Kinematics speed on subject 16's skeleton (31 joints, 56 dofs), single thread,
// poses drawn at random from trial 16_35's frames.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "kinematics/sincos.hpp"
#include "bench_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace {

using namespace posegeo;

struct Data {
  Skeleton skeleton;
  RowMatrixXd poses;  // 1024 frames of 16_35, shuffled
};

const Data& data() {
  static const Data d = [] {
    Data d;
    const std::string dir = bench::data_dir();
    d.skeleton = read_asf(dir + "/subjects/16/16.asf");
    const Motion m = read_amc(dir + "/subjects/16/16_35.amc.gz", d.skeleton);
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<int> pick(0, m.frames() - 1);
    d.poses.resize(1024, d.skeleton.dofs);
    for (int i = 0; i < d.poses.rows(); ++i) d.poses.row(i) = m.theta.row(pick(rng));
    return d;
  }();
  return d;
}

Eigen::Map<const Eigen::VectorXd> pose(const Data& d, std::size_t i) {
  return Eigen::Map<const Eigen::VectorXd>(d.poses.row(i % d.poses.rows()).data(), d.skeleton.dofs);
}

// The plain way, for comparison: fixed-size Eigen, R_b = R_parent·C·M·C⁻¹ with
// AngleAxis rotations, no folding.
void naive_fk(const Skeleton& s, const double* theta, std::vector<Eigen::Matrix3d>& R, double* F) {
  F[0] = F[1] = F[2] = 0;
  for (int b : s.order) {
    const Bone& B = s.bones[b];
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    for (std::size_t k = 0; k < B.dofs.size(); ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[static_cast<int>(B.dofs[k])] = 1;
      M = Eigen::AngleAxisd(theta[B.dof_offset + k], e).toRotationMatrix() * M;
    }
    const Eigen::Matrix3d Rp = B.parent < 0 ? Eigen::Matrix3d::Identity() : R[B.parent];
    R[b] = Rp * B.C * M * B.C.transpose();
    Eigen::Map<Eigen::Vector3d>(F + 3 * (b + 1)) =
        Eigen::Map<const Eigen::Vector3d>(F + 3 * (B.parent + 1)) + B.length * (R[b] * B.direction);
  }
}

void BM_ForwardKinematics(benchmark::State& state) {
  const Data& d = data();
  Eigen::VectorXd F(3 * d.skeleton.points());
  std::size_t i = 0;
  for (auto _ : state) {
    forward_kinematics(d.skeleton, pose(d, i++), F);
    benchmark::DoNotOptimize(F.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematics);

void BM_ForwardKinematicsNaiveEigen(benchmark::State& state) {
  const Data& d = data();
  Eigen::VectorXd F(3 * d.skeleton.points());
  std::vector<Eigen::Matrix3d> R(d.skeleton.num_bones());
  std::size_t i = 0;
  for (auto _ : state) {
    naive_fk(d.skeleton, pose(d, i++).data(), R, F.data());
    benchmark::DoNotOptimize(F.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematicsNaiveEigen);

void BM_ForwardKinematicsBatch(benchmark::State& state) {
  const Data& d = data();
  const auto n = state.range(0);
  RowMatrixXd thetas(n, d.skeleton.dofs);
  for (Eigen::Index i = 0; i < n; ++i) thetas.row(i) = d.poses.row(i % d.poses.rows());
  RowMatrixXd out(n, 3 * d.skeleton.points());
  for (auto _ : state) {
    forward_kinematics_batch(d.skeleton, thetas, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_ForwardKinematicsBatch)->Arg(8)->Arg(1024)->Arg(65536);

void BM_Jacobian(benchmark::State& state) {
  const Data& d = data();
  Eigen::MatrixXd J(3 * d.skeleton.points(), d.skeleton.dofs);
  std::size_t i = 0;
  for (auto _ : state) {
    jacobian(d.skeleton, pose(d, i++), J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Jacobian);

void BM_JacobianWithF(benchmark::State& state) {
  const Data& d = data();
  Eigen::MatrixXd J(3 * d.skeleton.points(), d.skeleton.dofs);
  Eigen::VectorXd F(3 * d.skeleton.points());
  std::size_t i = 0;
  for (auto _ : state) {
    jacobian(d.skeleton, pose(d, i++), J, &F);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(F.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_JacobianWithF);

void BM_MetricTrace(benchmark::State& state) {
  const Data& d = data();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(metric_trace(d.skeleton, pose(d, i++)));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MetricTrace);

void BM_MetricTensor(benchmark::State& state) {
  const Data& d = data();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(metric_tensor(d.skeleton, pose(d, i++)));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MetricTensor);

void BM_BoneDirections(benchmark::State& state) {
  const Data& d = data();
  Eigen::Matrix3Xd u(3, d.skeleton.num_bones());
  std::size_t i = 0;
  for (auto _ : state) {
    bone_directions(d.skeleton, pose(d, i++), u);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BoneDirections);

// The sin/cos of one pose's 56 angles: vectorised vs the C library.
void BM_SinCos56(benchmark::State& state) {
  const Data& d = data();
  double s[64], c[64];
  std::size_t i = 0;
  for (auto _ : state) {
    detail::sincos_array(pose(d, i++).data(), s, c, d.skeleton.dofs);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SinCos56);

void BM_SinCos56Libm(benchmark::State& state) {
  const Data& d = data();
  double s[64], c[64];
  std::size_t i = 0;
  for (auto _ : state) {
    const double* x = pose(d, i++).data();
    for (int k = 0; k < d.skeleton.dofs; ++k) {
      s[k] = std::sin(x[k]);
      c[k] = std::cos(x[k]);
    }
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SinCos56Libm);

}  // namespace
