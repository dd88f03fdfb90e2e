#pragma once
// What each fuzz target does with one input, shared by the libFuzzer targets
// (fuzz/fuzz_*.cpp) and the normal-build replay of fuzz/regressions
// (tests/io/fuzz_regressions_test.cpp), so a finding replays the same way in both.
//
// Each function parses the bytes, uses what it got the way the CLI would, and
// checks that the writer's output reads back to the same values. Expected
// rejections are posegeo::InputError (and UsageError for pose references); a
// broken round trip or invariant throws HarnessError, which both callers treat
// as a finding, like any other exception, crash or sanitizer report.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/core/limits.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/pose_ref.hpp"
#include "posegeo/core/skeleton.hpp"
#include "../src/core/utf8.hpp"

namespace posegeo::fuzz {

// The targets run under a 64 MiB memory limit (limits.hpp), far below libFuzzer's
// 2 GB -rss_limit_mb: an input whose frames or values would pass it meets
// posegeo's own check (an InputError, an expected rejection), so fuzzing covers
// that check instead of stopping at libFuzzer's out-of-memory report.
inline void use_small_memory_limit() { set_memory_limit(std::size_t{64} << 20); }

// A violated invariant: always a finding.
class HarnessError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

inline void require(bool ok, const std::string& what) {
  if (!ok) throw HarnessError(what);
}

// Open findings (fuzz/FINDINGS.md) that a fuzzing run may step over, so that it
// keeps exploring past them instead of stopping at the first input that shows
// one: POSEGEO_FUZZ_KNOWN=BVH-1,BVH-2. Replays and CI run strict (unset).
inline bool known(std::string_view id) {
  static const std::string list = [] {
    const char* v = std::getenv("POSEGEO_FUZZ_KNOWN");
    return "," + std::string(v ? v : "") + ",";
  }();
  return list.find("," + std::string(id) + ",") != std::string::npos;
}

// Runs a writer on data its reader accepted: any error it throws is a finding.
template <class F>
auto writer(const char* what, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw HarnessError(std::string(what) + " rejects what the reader accepted: " + e.what());
  }
}

// Values read back from written text: exact where the writer promises it
// (shortest round-trip numbers), else within a few ulps of the magnitude.
inline bool close(double a, double b) {
  if (a == b) return true;
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  return std::abs(a - b) <= 1e-13 * std::max(std::abs(a), std::abs(b));
}

inline void check_skeleton(const Skeleton& s) {
  require(s.num_bones() > 0, "accepted a skeleton with no bones");
  require(static_cast<int>(s.order.size()) == s.num_bones(), "order does not cover every bone");
  require(static_cast<int>(s.dof_bone.size()) == s.dofs, "dof_bone size != dofs");
  require(static_cast<int>(s.joint_names().size()) == s.joints(), "joint_names size != joints");
  require(static_cast<int>(s.dof_names().size()) == s.dofs, "dof_names size != dofs");
  const Eigen::VectorXd lo = s.lower_limits(), hi = s.upper_limits();
  for (int i = 0; i < s.dofs; ++i) require(!(lo[i] > hi[i]), "a lower limit above its upper limit");
  for (const Bone& b : s.bones) {
    require(b.parent >= -1 && b.parent < s.num_bones(), "bone parent out of range");
    require(b.direction.allFinite() && std::isfinite(b.length) && b.length >= 0, "bad bone numbers accepted");
    require(b.dofs.size() <= 3, "bone with more than 3 rotational dofs");
  }
}

// fuzz_asf: the ASF reader on its own.
inline Skeleton run_asf_body(std::string_view data) {
  Skeleton s = parse_asf(data, "fuzz.asf");
  check_skeleton(s);
  return s;
}

// fuzz_amc input: either AMC text read onto `fallback` (the CMU skeleton), or
// "ASF\n<asf text>\nAMC\n<amc text>", which fuzzes the AMC reader against
// skeletons of every shape (root orders, dof layouts) as well.
inline void run_amc_body(std::string_view data, const Skeleton& fallback) {
  static constexpr std::string_view kAsf = "ASF\n", kAmc = "\nAMC\n";
  Skeleton own;
  const Skeleton* sk = &fallback;
  std::string_view amc = data;
  if (data.substr(0, kAsf.size()) == kAsf) {
    const std::size_t split = data.find(kAmc);
    if (split == std::string_view::npos) return;
    own = parse_asf(data.substr(kAsf.size(), split - kAsf.size()), "fuzz.asf");
    check_skeleton(own);
    sk = &own;
    amc = data.substr(split + kAmc.size());
  }
  const Motion m = parse_amc(amc, *sk, "fuzz.amc");
  require(m.theta.cols() == sk->dofs, "theta has the wrong number of columns");
  require(m.root.rows() == m.theta.rows() && m.root.cols() == 6, "root has the wrong shape");
  require(static_cast<long>(m.frame_numbers.size()) == m.theta.rows(), "frame_numbers size != frames");
  require(m.theta.allFinite() && m.root.allFinite(), "non-finite angle accepted");
  for (std::size_t i = 1; i < m.frame_numbers.size(); ++i)
    require(m.frame_numbers[i] == m.frame_numbers[i - 1] + 1, "frame numbers do not increase by one");

  // What the CLI's `geodesic --out x.amc` writes must read back.
  const std::string text = writer("format_amc", [&] { return format_amc(m, *sk); });
  Motion back;
  try {
    back = parse_amc(text, *sk, "roundtrip.amc");
  } catch (const InputError& e) {
    throw HarnessError(std::string("format_amc output does not parse: ") + e.what());
  }
  require(back.theta.rows() == m.theta.rows() && back.theta.cols() == m.theta.cols(), "AMC round trip: shape");
  for (Eigen::Index i = 0; i < m.theta.size(); ++i)
    require(close(m.theta.data()[i], back.theta.data()[i]), "AMC round trip changed an angle");
  for (Eigen::Index f = 0; f < m.root.rows(); ++f)
    for (int c : sk->root.order)  // channels not in the root order are not written (they read as 0)
      require(close(m.root(f, c), back.root(f, c)), "AMC round trip changed a root value");
}

// fuzz_bvh: the BVH reader, the positions the CLI's fk/info compute, and the writer.
inline void run_bvh_body(std::string_view data) {
  BvhMotion b = parse_bvh(data, "fuzz.bvh");
  require(b.num_joints() > 0 && b.joints[0].parent == -1, "BVH without a root joint accepted");
  require(b.values.cols() == b.channels, "values columns != channels");
  require(static_cast<Eigen::Index>(b.frames()) == b.values.rows(), "frame count does not fit an int");
  require(b.frame_time > 0 && std::isfinite(b.frame_time), "bad frame time accepted");
  int running = 0;
  for (int j = 0; j < b.num_joints(); ++j) {
    BvhJoint& jt = b.joints[j];
    require(j == 0 || (jt.parent >= 0 && jt.parent < j), "joint parent not before the joint");
    // BVH-1: joints without CHANNELS (End Sites) keep channel_offset 0.
    if (jt.channels.empty() && known("BVH-1")) jt.channel_offset = running;
    require(jt.channel_offset == running, "channel offsets not in joint order (BVH-1)");
    running += static_cast<int>(jt.channels.size());
  }
  require(running == b.channels, "channel count mismatch");
  (void)b.rotation_dofs();
  for (int f = 0; f < b.frames() && f < 3; ++f) {
    const auto p = b.positions(f);
    require(p.rows() == b.num_joints(), "positions has the wrong number of rows");
  }
  // The writer runs one line per frame: guard the harness itself against a
  // frame count that no text holds (that is its own finding, see FINDINGS.md).
  require(b.channels > 0 || b.frames() <= static_cast<long>(data.size()) + 1,
          "BVH with no channels accepted a frame count its text does not hold");

  const std::string text = writer("format_bvh", [&] { return format_bvh(b); });
  BvhMotion back;
  try {
    back = parse_bvh(text, "roundtrip.bvh");
  } catch (const InputError& e) {
    throw HarnessError(std::string("format_bvh output does not parse: ") + e.what());
  }
  require(back.num_joints() == b.num_joints() && back.channels == b.channels, "BVH round trip: joints");
  for (int j = 0; j < b.num_joints(); ++j) {
    const BvhJoint &x = b.joints[j], &y = back.joints[j];
    require(x.name == y.name && x.parent == y.parent && x.end_site == y.end_site && x.channels == y.channels &&
                x.offset == y.offset,
            "BVH round trip changed joint '" + x.name + "'");
  }
  require(back.values.rows() == b.values.rows(), "BVH round trip: frames");
  for (Eigen::Index i = 0; i < b.values.size(); ++i)
    require(b.values.data()[i] == back.values.data()[i], "BVH round trip changed a value");
  require(back.frame_time == b.frame_time, "BVH round trip changed the frame time");

  // The BVH as a kinematic model: built, or refused with an InputError (varying
  // non-root position channels, names the model cannot hold); never anything else.
  Skeleton model;
  try {
    model = bvh_skeleton(b);
  } catch (const InputError&) {
    return;
  }
  require(model.joints() == b.num_joints(), "BVH model has another joint count than the file");
  require(model.dofs == b.rotation_dofs(), "BVH model has another dof count than the file's rotation channels");
  // F's points: the root first, each joint at a point no later than itself.
  require(model.points() >= 1 && model.points() <= model.joints() && model.point_joints[0] == 0,
          "BVH model's points do not fit its joints");
  for (int j = 0; j < model.joints(); ++j)
    require(model.point_joints[model.joint_point[j]] <= j, "a BVH joint sits at a later joint's point");
  const Motion m = bvh_motion(b, model);
  require(m.frames() == b.frames() && m.dofs() == model.dofs, "BVH motion does not fit its model");
  const BvhMotion again = make_bvh(m, model);
  require(again.num_joints() == b.num_joints() && again.channels == b.channels, "BVH model written back: joints");
}

// fuzz_pose_ref: FILE@INDEX.
inline void run_pose_ref(std::string_view data) {
  const PoseRef r = parse_pose_ref(data);
  require(!r.file.empty(), "empty file name accepted");
  const std::size_t at = data.rfind('@');
  // Negative indices count from the end; only a '-' before the digits makes one.
  require(r.index >= 0 || (at != std::string_view::npos && data[at + 1] == '-'), "negative index without '-'");
  if (at == std::string_view::npos) {
    require(r.file == data && r.index == 0, "bare FILE not taken whole");
  } else {
    require(r.file == data.substr(0, at), "file is not the text before the last '@'");
    require(std::to_string(r.index).size() <= data.size() - at - 1, "index longer than its digits");
  }
}

// A rejection's message (what the CLI prints and Python turns into str) must be
// printable UTF-8 whatever bytes the input held: file bytes reach messages only
// through scan::quote.
inline bool readable(std::string_view m) { return detail::printable_utf8(m) == m; }

template <class F>
auto checked(F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    require(readable(e.message()), "rejection message is not printable UTF-8: " + e.message());
    throw;
  }
}

inline Skeleton run_asf(std::string_view data) { return checked([&] { return run_asf_body(data); }); }
inline void run_amc(std::string_view data, const Skeleton& fallback) {
  checked([&] { run_amc_body(data, fallback); });
}
inline void run_bvh(std::string_view data) { checked([&] { run_bvh_body(data); }); }

}  // namespace posegeo::fuzz
