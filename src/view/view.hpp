#pragma once
// The browser viewer (`posegeo view`, issue 14): builds a scene's data from loaded skeletons
// and motions, and writes it into the self-contained page bundled from viewer/ at build time.
// C++ writes only data; the page's code is viewer/src (see viewer/README.md for the JSON).
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "posegeo/dataset/knn_files.hpp"
#include "posegeo/dataset/motion_loader.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"


namespace posegeo::view {

using Json = nlohmann::ordered_json;

// True when the build bundled the page (npm was there); otherwise write_page throws.
bool page_available();
// What to do when it is not.
std::string page_missing_message();

// ---- what a page may be and cost (docs/limits.md, "Memory" and "Outputs"), checked by every
// entry point (the CLI, Python) before any work.
// The page's path ends in .html (or .htm) and the page was built, else UsageError naming
// `option` ("--out", "out"). The caller then checks it against its inputs (check_outputs).
void check_page_path(const std::string& option, const std::string& path);
// Each joint coordinate a page draws takes 8 bytes as a double, 16 as a JSON value and at most
// 25 as text ("-1.2345678901234567e+308,"): the text is streamed to the file, but a browser
// must hold it, so a page stays within the limit too.
inline constexpr double kPageBytesPerCoordinate = 8 + 16 + 25;
// check_memory of a page of `coordinates` joint coordinates: InputError naming `file`,
// `what` the page, `advice` how to ask for less ("or keep fewer frames with --stride K").
void check_page_memory(double coordinates, const std::string& what, const std::string& file,
                       const std::string& advice);
// The same for the embedding of n frames on `joints` joints: its poses, and its n × n distance
// matrix with classical MDS's two n × n working copies (the double-centred Gram, a solver's).
void check_embedding_memory(double n, int joints, const std::string& file, const std::string& advice);

// The drawing model of a skeleton: {"joints": names, "parents": joint index of each joint's
// parent (-1 for the root)}: joint j > 0 is the end of bone j−1 and its parent joint is
// bones[j-1].parent + 1, whichever format the model came from (BVH: the file's joints and
// End Sites in file order).
Json skeleton_json(const Skeleton& s);

// Joint positions of frames, F stacked per row (frames × 3·joints), as the flat array the
// page reads, rounded to 1e-7 (length units; the tests compare to 1e-6).
Json positions_json(const Eigen::Ref<const RowMatrixXd>& F);
// F of the frames `frames` of a motion, frames × 3·joints: global (root channels applied, as
// fk --global) or pose-only (root at the origin, unrotated).
RowMatrixXd motion_positions(const Skeleton& s, const Motion& m, const std::vector<int>& frames, bool pose_only);
// Pose-only F of every row of `thetas`.
RowMatrixXd pose_positions(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas);

// One animated skeleton of the motion scene.
struct Actor {
  std::string label;
  double fps = 120;
  Json skeleton;           // skeleton_json(...)
  RowMatrixXd positions;   // frames × 3·joints, world frame
};
Json motion_scene(const std::vector<Actor>& actors, const std::string& title = {});

// The straight line in angles and the exact geodesic between two poses (pose-only).
// The geodesic's measure specification (segments, limits, regularisation, time limit).
struct BetweenOptions : MeasureSpec {
  BetweenOptions() { metric = Metric::Geodesic; }
  bool bound = true;  // also report ‖F(θ₁) − F(θ₂)‖
};
Json between_scene(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a,
                   const Eigen::Ref<const Eigen::VectorXd>& b, const std::string& label_a,
                   const std::string& label_b, const BetweenOptions& options = {});

// The 2-D classical MDS of frames: groups (motions) of rows of θ, each row labelled by its
// frame index in its motion.
struct EmbeddingGroup {
  std::string label;
  RowMatrixXd thetas;
  std::vector<long> frames;
};
struct EmbeddingOptions : MeasureSpec {
  int threads = 0;
};
Json embedding_scene(const Skeleton& s, const std::vector<EmbeddingGroup>& groups,
                     const EmbeddingOptions& options = {}, const std::string& title = {});
// The same from a precomputed embedding (n × 2 coordinates, rows in group order).
Json embedding_scene(const Skeleton& s, const std::vector<EmbeddingGroup>& groups,
                     const Eigen::Ref<const Eigen::MatrixXd>& xy, const std::string& metric_label,
                     const std::string& title = {});

// One query and its neighbours: pose-only θ of each (the neighbours' in the order of the file).
struct NeighbourQuery {
  std::string label;
  Eigen::VectorXd theta;
  struct Neighbour {
    long row = 0;
    std::string file;
    long index = 0;
    double distance = 0;
    Eigen::VectorXd theta;
  };
  std::vector<Neighbour> neighbours;
};
Json neighbours_scene(const Skeleton& s, const std::vector<NeighbourQuery>& queries,
                      const std::string& metric_label = {}, const std::string& source = {});

// The queries `show` (row numbers of k.indices) of knn's files with their
// neighbours, every pose read through `loader` as the rows file names it (any
// format: AMC, BVH). `query_thetas`/`query_labels`: the query poses when knn
// was given --query (one row per row of k.indices); empty: the queries are the
// database rows themselves (a k-NN graph). The CLI and Python both build the
// neighbours scene with this.
std::vector<NeighbourQuery> neighbour_queries(const KnnFiles& k, MotionLoader& loader, const std::vector<long>& show,
                                              const RowMatrixXd& query_thetas = {},
                                              const std::vector<std::string>& query_labels = {});

// Several scenes in one page (reproduce's results/viewer.html): a menu switches between them.
Json scene_list(const std::vector<std::pair<std::string, Json>>& named_scenes, const std::string& title);

// The page with `data` embedded, written through OutputFiles (temporary, then rename) with the
// JSON streamed into it, never held as text; throws UsageError when the page was not built.
void write_page(const std::string& path, const Json& data);

}  // namespace posegeo::view
