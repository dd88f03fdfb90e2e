// Loads an ASF skeleton and an AMC motion, prints F(θ) of the first frame and the
// distances between the first frame and the frame one second later.
//   posegeo_example [SUBJECT.asf TRIAL.amc[.gz]]
// Without arguments it takes subject 16's trial 16_35 from the CMU data, found as the
// command line finds it (--data, $POSEGEO_DATA, ./data/cmu, ../shared/data/cmu).
#include <posegeo/dataset/data_path.hpp>
#include <posegeo/core/error.hpp>
#include <posegeo/io/amc.hpp>
#include <posegeo/io/asf.hpp>
#include <posegeo/kinematics/kinematics.hpp>
#include <posegeo/measures/measures.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  try {
    std::string asf, amc;
    if (argc == 3) {
      asf = argv[1];
      amc = argv[2];
    } else if (argc == 1) {
      const std::string dir = posegeo::find_data_dir();
      asf = dir + "/subjects/16/16.asf";
      amc = dir + "/subjects/16/16_35.amc.gz";
    } else {
      std::fprintf(stderr, "usage: %s [SUBJECT.asf TRIAL.amc]\n", argv[0]);
      return 2;
    }
    const posegeo::Skeleton skeleton = posegeo::read_asf(asf);
    const posegeo::Motion motion = posegeo::read_amc(amc, skeleton);
    const Eigen::VectorXd a = motion.theta.row(0).transpose();
    const int later = std::min(motion.frames() - 1, static_cast<int>(motion.fps));
    const Eigen::VectorXd b = motion.theta.row(later).transpose();

    const Eigen::VectorXd F = posegeo::forward_kinematics(skeleton, a);
    const auto names = skeleton.joint_names();
    std::printf("joints %d, dofs %d, frames %d\n", skeleton.joints(), skeleton.dofs, motion.frames());
    for (int j = 0; j < skeleton.joints(); ++j)
      std::printf("F %-12s %10.6f %10.6f %10.6f\n", names[j].c_str(), F[3 * j], F[3 * j + 1], F[3 * j + 2]);
    for (posegeo::Metric m : posegeo::all_metrics()) {
      const std::string name(posegeo::metric_name(m));
      std::printf("distance %s frame 0 to %d: %.9g\n", name.c_str(), later, posegeo::distance(skeleton, m, a, b));
    }
    return 0;
  } catch (const posegeo::InputError& e) {
    std::fprintf(stderr, "posegeo_example: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "posegeo_example: %s\n", e.what());
    return 1;
  }
}
