#include "context.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>

#include "posegeo/core/error.hpp"
#include "posegeo/core/threads.hpp"

namespace posegeo::experiments {

DataSet::DataSet(std::string dir) : dir_(std::move(dir)), manifest_(read_manifest(dir_)) {
  motions_.assign(manifest_.size(), nullptr);
}

MotionLoader& DataSet::loader_of(int row) {
  const ManifestEntry& e = entry(row);
  auto& l = loaders_[{e.asf, e.fps}];
  if (!l) {
    skeleton(e.asf);  // every loader of an ASF reads onto its one model (experiments compare models by address)
    LoadOptions o;
    o.source_fps = e.fps;
    l = std::make_unique<MotionLoader>(skeletons_.at(e.asf), o);
  }
  return *l;
}

const Skeleton& DataSet::skeleton(const std::string& asf) {
  auto it = skeletons_.find(asf);
  if (it == skeletons_.end()) {
    MotionLoader one(LoadOptions{path(asf), std::nullopt});
    it = skeletons_.emplace(asf, one.shared_model()).first;
  }
  return *it->second;
}

void DataSet::load(const std::vector<int>& rows, int threads) {
  std::vector<int> todo;
  for (int r : rows)
    if (!loaded(r) && std::find(todo.begin(), todo.end(), r) == todo.end()) todo.push_back(r);
  // Loaders and their models first (the maps are not safe to grow from several threads).
  std::vector<MotionLoader*> loader(todo.size());
  for (std::size_t i = 0; i < todo.size(); ++i) loader[i] = &loader_of(todo[i]);

  std::vector<std::exception_ptr> errors(todo.size());
  const int n = static_cast<int>(todo.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    try {
      motions_[todo[i]] = &loader[i]->motion(path(manifest_[todo[i]].file));
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  // The first failing trial in manifest order, whatever the threads did.
  for (std::size_t i = 0; i < todo.size(); ++i)
    if (errors[i]) std::rethrow_exception(errors[i]);
  for (int r : todo) {
    const ManifestEntry& e = manifest_[r];
    if (motions_[r]->frames() != e.frames)
      warnings_.push_back(e.trial + ": manifest says " + std::to_string(e.frames) + " frames, " +
                          e.file + " has " + std::to_string(motions_[r]->frames()));
  }
}

const Motion& DataSet::motion(int row) const {
  if (!loaded(row)) throw std::logic_error("motion of " + entry(row).trial + " was not loaded");
  return *motions_[row];
}

void Context::say(const std::string& line) const {
  if (options.progress) options.progress(line);
}

PairwiseOptions Context::pairwise(Metric m, bool with_progress) const {
  PairwiseOptions p;
  p.metric = m;
  p.segments = 10;
  p.threads = threads;
  if (m == Metric::Geodesic) {
    p.geodesic_warm_start = geodesic_warm_start;
    p.geodesic_status_counts = geodesic_status_counts;
  }
  if (with_progress && options.progress) {
    // About every 10 %, so an exact-geodesic matrix shows it is alive.
    auto last = std::make_shared<int>(-1);
    std::string name(metric_name(m));
    auto progress = options.progress;
    p.progress = [last, name, progress](std::size_t done, std::size_t all) {
      const int tenth = all ? static_cast<int>(10 * done / all) : 10;
      if (tenth != *last) {
        *last = tenth;
        progress("    " + name + ": " + std::to_string(done) + " / " + std::to_string(all) + " pairs");
      }
    };
  }
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

RowMatrixXd frames_on(const Motion& motion, const Skeleton& from, const Skeleton& to,
                      const std::vector<int>& frames) {
  Motion part;
  part.source = motion.source;
  part.fps = motion.fps;
  part.theta.resize(static_cast<Eigen::Index>(frames.size()), motion.dofs());
  part.root.resize(static_cast<Eigen::Index>(frames.size()), 6);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    part.theta.row(i) = motion.theta.row(frames[i]);
    if (motion.root.rows() == motion.theta.rows()) part.root.row(i) = motion.root.row(frames[i]);
    else part.root.row(i).setZero();
  }
  if (&from == &to) return part.theta;
  return retarget(part, from, to).theta;
}

nlohmann::json skipped(const std::string& reason) { return {{"skipped", reason}}; }

std::vector<std::string> trial_ids(const DataSet& data, const std::vector<int>& rows) {
  std::vector<std::string> ids;
  for (int r : rows) ids.push_back(data.entry(r).trial);
  return ids;
}

int resolve_threads(int threads) { return thread_count(threads); }

}  // namespace posegeo::experiments
