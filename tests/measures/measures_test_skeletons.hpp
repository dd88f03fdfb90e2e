#pragma once
// Small skeletons built in code for the measures and geodesic tests, and the
// CMU trials they use. Closed forms are computed here with Eigen's own rotations,
// independently of posegeo's kinematics.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::test {

inline Bone make_bone(const std::string& name, int parent, Eigen::Vector3d direction, double length,
                      std::vector<Axis> dofs, Eigen::Vector3d axis_degrees = Eigen::Vector3d::Zero()) {
  Bone b;
  b.name = name;
  b.parent = parent;
  b.direction = direction;
  b.length = length;
  b.axis_angles = axis_degrees * (M_PI / 180.0);
  b.dofs = std::move(dofs);
  const double inf = std::numeric_limits<double>::infinity();
  b.limits.assign(b.dofs.size(), {-inf, inf});
  return b;
}

inline Skeleton make_skeleton(std::vector<Bone> bones) {
  Skeleton s;
  s.name = "test";
  s.source = "test.asf";
  s.bones = std::move(bones);
  s.finalize();
  return s;
}

// One bone of length l pointing along y, dofs "rx rz": its end moves on a sphere.
inline Skeleton sphere_skeleton(double l) {
  return make_skeleton({make_bone("b", -1, Eigen::Vector3d::UnitY(), l, {Axis::X, Axis::Z})});
}

// The end direction of sphere_skeleton's bone for θ = (rx, rz): M = Rz·Rx (first listed first).
inline Eigen::Vector3d sphere_direction(double rx, double rz) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX())) *
         Eigen::Vector3d::UnitY();
}

inline double angle_between(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// The discrete great circle: N equal chords of a sphere of radius l spanning angle α.
inline double discrete_great_circle(double l, double alpha, int N) {
  return N * 2 * l * std::sin(alpha / (2 * N));
}

struct Trial {
  Skeleton skeleton;
  Motion motion;
};

// Subject 16's skeleton and one of its trials (16_15 walk, 16_35 run), loaded once.
inline const Trial& cmu_trial(const std::string& name) {
  static std::map<std::string, Trial> cache;  // node-based: references stay valid
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Trial t;
  t.skeleton = read_asf(cmu("subjects/16/16.asf"));
  t.motion = read_amc(cmu("subjects/16/" + name + ".amc.gz"), t.skeleton);
  return cache.emplace(name, std::move(t)).first->second;
}

#ifndef POSEGEO_PYTHON3
#define POSEGEO_PYTHON3 "/usr/bin/python3"
#endif

// Runs a Python script with /usr/bin/python3 (numpy, scipy) and returns its
// stdout; throws, so the test fails, when it cannot run.
inline std::string run_python(const std::string& script) {
  char dir_template[] = "/tmp/posegeo_measures_test_XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (!dir) throw std::runtime_error("mkdtemp failed");
  const std::string base(dir), py = base + "/script.py", out = base + "/out.txt", err = base + "/err.txt";
  std::ofstream(py) << script;
  const int rc = std::system((std::string(POSEGEO_PYTHON3) + " " + py + " > " + out + " 2> " + err).c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string text = slurp(out), error = slurp(err);
  for (const auto& f : {py, out, err}) std::remove(f.c_str());
  rmdir(base.c_str());
  if (rc != 0) throw std::runtime_error("python cross-check failed (" POSEGEO_PYTHON3 " with numpy, scipy):\n" + error);
  return text;
}

}  // namespace posegeo::test
