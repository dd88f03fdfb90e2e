#pragma once
// What the subcommands share: loading skeletons and motions by the reference-
// skeleton rule, FILE@INDEX poses, thread counts and JSON output.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "posegeo/motion.hpp"
#include "posegeo/skeleton.hpp"

namespace posegeo::cli {

using Json = nlohmann::ordered_json;

bool is_bvh(const std::string& path);

// The ASF that sits beside an AMC motion (CMU naming: subjects/16/16_35.amc.gz ->
// subjects/16/16.asf, or the only .asf in its folder); nullopt when there is none.
std::optional<std::string> own_asf(const std::string& motion_path);

// Loads motions onto ONE reference skeleton (conventions.md, cross-subject work): an
// AMC whose own ASF sits beside it is read with that ASF, then mapped by bone name
// onto the reference; a mismatch is an input error.
class MotionSet {
 public:
  // asf: the --asf option (may be empty: then the first motion's own ASF is the reference).
  MotionSet(std::string asf, double source_fps);
  // The reference skeleton; `first_motion` finds it when --asf was not given.
  const Skeleton& skeleton(const std::string& first_motion = {});
  const Motion& motion(const std::string& path);
  // The pose of a FILE@INDEX reference, θ in radians; bad index -> UsageError.
  Eigen::VectorXd pose(const std::string& ref);

 private:
  std::string asf_;
  double fps_;
  std::unique_ptr<Skeleton> reference_;
  std::map<std::string, Skeleton> own_;
  std::map<std::string, Motion> motions_;
};

// --threads T (default: all cores).
void add_threads_option(CLI::App* cmd, int& threads);
int resolve_threads(int threads);

// Prints one JSON object on stdout (NaN/inf as null).
void print_json(const Json& j);

}  // namespace posegeo::cli

namespace posegeo {
struct GeodesicSummary;
}
namespace posegeo::cli {
// The `geodesic` object of cli.md.
Json summary_json(const GeodesicSummary& s);
// --segments N, checked to be at least 1.
void add_segments_option(CLI::App* cmd, int& segments);
}  // namespace posegeo::cli
namespace posegeo::cli {
// Fails early (UsageError) when `path`'s folder does not exist or cannot be written,
// so a long computation does not end in a write error.
void check_output_path(const std::string& path);
}  // namespace posegeo::cli
