#pragma once
// The one loading path: motion files of any format (ASF/AMC, BVH) read onto ONE
// reference model by joint name (conventions.md, cross-subject work), for the
// CLI, the experiments and Python alike.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "posegeo/io/bvh.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

bool is_bvh_path(std::string_view path);  // .bvh, .bvh.gz (any case)
bool is_asf_path(std::string_view path);  // .asf, .asf.gz

// The ASF that belongs to an AMC motion (CMU naming: subjects/16/16_35.amc.gz ->
// subjects/16/16.asf, or the only .asf in its folder); nullopt when there is none.
std::optional<std::string> own_asf(const std::string& motion_path);

// A model file: an ASF skeleton, or the hierarchy of a BVH (read as `bvh` says).
Skeleton read_model(const std::string& path, const BvhReading& bvh = {});

struct LoadOptions {
  // The reference model (.asf or .bvh); empty: the first motion's own model.
  std::string reference;
  // Frame rate of AMC files, which carry none (default 120 Hz, the CMU rate). A
  // BVH has its own Frame Time: giving this for one is a usage error.
  std::optional<double> source_fps;
  // How BVH position channels are read (--position-tolerance, --position-channels).
  BvhReading bvh;
};

// Reads motions onto the reference model and keeps them; a motion whose own
// model (the ASF beside an AMC, a BVH's hierarchy) is another file is read with
// it and mapped by joint name, and a mismatch is an InputError listing the
// joints that differ. Thread-safe.
class MotionLoader {
 public:
  explicit MotionLoader(LoadOptions options = {});
  // Onto a model already in memory (a Python Skeleton, the experiments'
  // reference); options.reference is then not used.
  explicit MotionLoader(std::shared_ptr<const Skeleton> reference, LoadOptions options = {});

  // The reference model; `first_motion` finds it when no reference was given.
  const Skeleton& model(const std::string& first_motion = {});
  std::shared_ptr<const Skeleton> shared_model(const std::string& first_motion = {});
  // A motion on the reference model (read once).
  const Motion& motion(const std::string& path);
  // Reads the motions not read yet, on up to `threads` threads (0: thread_count()).
  void load(const std::vector<std::string>& paths, int threads = 0);
  // θ (radians) of a FILE@INDEX pose; INDEX < 0 counts from the end. A bad index is a UsageError.
  Eigen::VectorXd pose(std::string_view ref);
  // The motion and 0-based frame index of a FILE@INDEX pose.
  std::pair<const Motion*, int> frame(std::string_view ref);

 private:
  const Skeleton& own_model(const std::string& path);
  Motion read_motion(const std::string& path);

  LoadOptions options_;
  std::mutex mutex_;
  std::shared_ptr<const Skeleton> reference_;
  std::map<std::string, std::unique_ptr<Skeleton>> own_;
  std::map<std::string, std::unique_ptr<Motion>> motions_;
};

}  // namespace posegeo
