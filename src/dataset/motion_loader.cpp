#include "posegeo/dataset/motion_loader.hpp"

#include <atomic>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <thread>

#include "posegeo/core/error.hpp"
#include "posegeo/core/limits.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/core/pose_ref.hpp"
#include "posegeo/core/threads.hpp"

namespace fs = std::filesystem;

namespace posegeo {
namespace {

bool ends_with_ci(std::string_view s, std::string_view e) {
  if (s.size() < e.size()) return false;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - e.size() + i])) != e[i]) return false;
  return true;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return a == b || fs::equivalent(a, b, ec);
}

}  // namespace

bool is_bvh_path(std::string_view p) { return ends_with_ci(p, ".bvh") || ends_with_ci(p, ".bvh.gz"); }
bool is_asf_path(std::string_view p) { return ends_with_ci(p, ".asf") || ends_with_ci(p, ".asf.gz"); }

std::optional<std::string> own_asf(const std::string& motion_path) {
  std::error_code ec;
  fs::path p(motion_path);
  fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::string stem = p.filename().string();
  // CMU naming: SUBJECT_TRIAL.amc beside SUBJECT.asf (digits only, so other
  // files that merely share a prefix are not taken for a skeleton).
  auto us = stem.find('_');
  if (us != std::string::npos && us > 0 && stem.find_first_not_of("0123456789") == us) {
    fs::path candidate = dir / (stem.substr(0, us) + ".asf");
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  std::optional<std::string> only;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".asf") {
      if (only) return std::nullopt;  // several: none is "its own"
      only = it->path().string();
    }
  }
  return only;
}

Skeleton read_model(const std::string& path, const BvhReading& bvh) {
  if (is_bvh_path(path)) return bvh_skeleton(read_bvh(path), bvh);
  return read_asf(path);
}

MotionLoader::MotionLoader(LoadOptions options) : options_(std::move(options)) {
  if (options_.source_fps) check_range("--source-fps", *options_.source_fps, kMinFrameRate, kMaxFrameRate, "Hz");
  const double tol = options_.bvh.position_tolerance;
  if (!(std::isfinite(tol) && tol >= 0))
    throw UsageError("--position-tolerance: " + number_text(tol) + " is not a finite number >= 0");
}

MotionLoader::MotionLoader(std::shared_ptr<const Skeleton> reference, LoadOptions options)
    : MotionLoader(std::move(options)) {
  if (!reference || !reference->finalized()) throw UsageError("MotionLoader: the reference model is not finalized");
  reference_ = std::move(reference);
}

std::shared_ptr<const Skeleton> MotionLoader::shared_model(const std::string& first_motion) {
  std::lock_guard lock(mutex_);
  if (!reference_) {
    std::string path = options_.reference;
    if (path.empty() && !first_motion.empty()) {
      if (is_bvh_path(first_motion)) path = first_motion;
      else if (auto own = own_asf(first_motion)) path = *own;
    }
    if (path.empty())
      throw UsageError("no skeleton: give --asf S.asf (no .asf file found beside " + first_motion + ")");
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, 0, "no such file");
    reference_ = std::make_shared<const Skeleton>(read_model(path, options_.bvh));
  }
  return reference_;
}

const Skeleton& MotionLoader::model(const std::string& first_motion) { return *shared_model(first_motion); }

const Skeleton& MotionLoader::own_model(const std::string& path) {
  std::lock_guard lock(mutex_);
  auto it = own_.find(path);
  if (it == own_.end()) it = own_.emplace(path, std::make_unique<Skeleton>(read_model(path, options_.bvh))).first;
  return *it->second;
}

Motion MotionLoader::read_motion(const std::string& path) {
  const Skeleton& ref = model(path);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, 0, "no such file");
  if (is_bvh_path(path)) {
    if (options_.source_fps)
      throw UsageError("--source-fps: " + path + " is a BVH, which has its own Frame Time");
    const BvhMotion bvh = read_bvh(path);
    if (same_file(path, ref.source)) return bvh_motion(bvh, ref);
    const Skeleton own = bvh_skeleton(bvh, options_.bvh);
    return retarget(bvh_motion(bvh, own), own, ref);
  }
  if (ref.format == ModelFormat::Bvh && !own_asf(path))
    throw InputError(path, 0, "an AMC motion needs its ASF skeleton beside it to be read onto the BVH model " + ref.source);
  const double fps = options_.source_fps.value_or(120.0);
  auto own = own_asf(path);
  if (own && !same_file(*own, ref.source)) {
    const Skeleton& sk = own_model(*own);
    return retarget(read_amc(path, sk, fps), sk, ref);
  }
  return read_amc(path, ref, fps);
}

const Motion& MotionLoader::motion(const std::string& path) {
  {
    std::lock_guard lock(mutex_);
    auto it = motions_.find(path);
    if (it != motions_.end()) return *it->second;
  }
  auto m = std::make_unique<Motion>(read_motion(path));
  std::lock_guard lock(mutex_);
  return *motions_.emplace(path, std::move(m)).first->second;
}

void MotionLoader::load(const std::vector<std::string>& paths, int threads) {
  if (paths.empty()) return;
  model(paths.front());
  std::vector<std::string> todo;
  {
    std::lock_guard lock(mutex_);
    for (const auto& p : paths)
      if (!motions_.count(p) && (todo.empty() || todo.back() != p)) todo.push_back(p);
  }
  const int n = std::min<int>(thread_count(threads), static_cast<int>(todo.size()));
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(todo.size());
  auto work = [&] {
    for (std::size_t i; (i = next++) < todo.size();) {
      try {
        motion(todo[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (auto& e : errors)  // the first failing file in the order given
    if (e) std::rethrow_exception(e);
}

std::pair<const Motion*, int> MotionLoader::frame(std::string_view text) {
  const PoseRef ref = parse_pose_ref(text);
  const Motion& m = motion(ref.file);
  const long i = ref.index < 0 ? m.frames() + ref.index : ref.index;
  if (i < 0 || i >= m.frames())
    throw UsageError("pose " + std::string(text.substr(0, 200)) + ": index " + std::to_string(ref.index) +
                     " is outside " + ref.file + " (" + std::to_string(m.frames()) + " frames, indices 0.." +
                     std::to_string(m.frames() - 1) + ", or -1..-" + std::to_string(m.frames()) + " from the end)");
  return {&m, static_cast<int>(i)};
}

Eigen::VectorXd MotionLoader::pose(std::string_view text) {
  auto [m, i] = frame(text);
  return m->theta.row(i).transpose();
}

}  // namespace posegeo
