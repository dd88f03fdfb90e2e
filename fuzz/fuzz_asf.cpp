// libFuzzer target: the ASF reader, then forward kinematics and the Jacobian
// on every skeleton it accepts (what `posegeo info` and `fk` do next).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "harness.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace {

void kinematics(const posegeo::Skeleton& s) {
  // Bounded work per input: J is 3·joints × dofs.
  if (static_cast<long>(s.joints()) * (s.dofs + 1) > 200000) return;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(s.dofs);
  for (int i = 0; i < s.dofs; ++i) theta[i] = 0.3 * (i % 7) - 1.0;
  const Eigen::VectorXd F = posegeo::forward_kinematics(s, theta);
  posegeo::fuzz::require(F.size() == 3 * s.joints(), "F has the wrong size");
  Eigen::MatrixXd J(3 * s.joints(), s.dofs);
  Eigen::VectorXd F2;
  posegeo::jacobian(s, theta, J, &F2);
  posegeo::fuzz::require(F2.size() == F.size(), "jacobian's F has the wrong size");
  Eigen::Matrix3Xd u(3, s.num_bones());
  posegeo::bone_directions(s, theta, u);
  posegeo::Vector6d root;
  root << 1, 2, 3, 0.1, 0.2, 0.3;
  (void)posegeo::forward_kinematics_global(s, theta, root);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  posegeo::fuzz::use_small_memory_limit();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    kinematics(posegeo::fuzz::run_asf(text));
  } catch (const posegeo::InputError&) {
  } catch (const std::exception& e) {
    std::cerr << "fuzz_asf: unexpected exception: " << e.what() << "\n";
    std::abort();
  }
  return 0;
}
