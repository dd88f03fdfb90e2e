#pragma once
// What every experiment of `reproduce` shares: the data folder (manifest,
// skeletons, motions loaded on demand), the options, the reference skeleton for
// cross-trial work, and small helpers.
#include <Eigen/Core>
#include <chrono>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/dataset/motion_loader.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/measures/pairwise.hpp"
#include "posegeo/experiments/reproduce.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::experiments {

// The data folder through the data-set layer: each trial is read by the library's
// one loading path (MotionLoader, onto its own ASF, at the manifest's frame rate),
// so the experiments have no reader of their own.
class DataSet {
 public:
  explicit DataSet(std::string dir);

  const std::string& dir() const { return dir_; }
  const std::vector<ManifestEntry>& manifest() const { return manifest_; }
  int size() const { return static_cast<int>(manifest_.size()); }
  const ManifestEntry& entry(int row) const { return manifest_.at(row); }
  std::string path(const std::string& relative) const { return dir_ + "/" + relative; }

  // The skeleton of an ASF path relative to the folder (read once).
  const Skeleton& skeleton(const std::string& asf);
  const Skeleton& skeleton_of(int row) { return skeleton(entry(row).asf); }
  // The same for a trial already loaded, without touching the cache (thread-safe).
  const Skeleton& skeleton_of_loaded(int row) const { return *skeletons_.at(entry(row).asf); }

  // Reads the motions of `rows` not read yet, in parallel over trials.
  void load(const std::vector<int>& rows, int threads);
  bool loaded(int row) const { return motions_.at(row) != nullptr; }
  // A loaded motion, on its own skeleton.
  const Motion& motion(int row) const;
  // Where a motion's frame count differs from the manifest's `frames`.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  // The loader of a trial: one per (ASF, frame rate), made before any parallel read.
  MotionLoader& loader_of(int row);

  std::string dir_;
  std::vector<ManifestEntry> manifest_;
  std::map<std::pair<std::string, double>, std::unique_ptr<MotionLoader>> loaders_;
  std::map<std::string, std::shared_ptr<const Skeleton>> skeletons_;
  std::vector<const Motion*> motions_;  // owned by the loaders
  std::vector<std::string> warnings_;
};

struct Context {
  ReproduceOptions options;
  DataSet* data = nullptr;
  int threads = 1;                  // resolved: never 0
  std::string reference_asf;        // relative path of the reference skeleton
  const Skeleton* reference = nullptr;
  std::string figures_data_dir;     // OUT/figures-data
  // Exact-geodesic matrices (--exact): rows warm-started (PairwiseOptions::
  // geodesic_warm_start) and, when set, every solve's status counted and the
  // matrices' wall time added here.
  bool geodesic_warm_start = false;
  std::map<std::string, long>* geodesic_status_counts = nullptr;
  double* geodesic_seconds = nullptr;

  void say(const std::string& line) const;
  PairwiseOptions pairwise(Metric m, bool with_progress = false) const;
};

// Seconds since `start`.
double seconds_since(std::chrono::steady_clock::time_point start);

// Order statistics of a sample (linear interpolation between order statistics,
// numpy's default): q in [0, 1].
double quantile(std::vector<double> values, double q);
double mean(const std::vector<double>& values);

// A motion's rows `frames`, read by bone name onto `to`.
RowMatrixXd frames_on(const Motion& motion, const Skeleton& from, const Skeleton& to,
                      const std::vector<int>& frames);

nlohmann::json skipped(const std::string& reason);
std::vector<std::string> trial_ids(const DataSet& data, const std::vector<int>& rows);

// The number of threads `threads` stands for (0 = all cores).
int resolve_threads(int threads);

}  // namespace posegeo::experiments
