// The data of the viewer's scenes (include/posegeo/view.hpp; the JSON is described in
// viewer/README.md) and the page it is written into.
#include "view.hpp"

#include <cmath>

#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/io/output_files.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/learn/mds.hpp"
#include "posegeo/core/limits.hpp"
#include "posegeo/measures/pairwise.hpp"

// The page bundled from viewer/ by the build (page_blob.cpp); empty when npm was missing.
extern "C" const char posegeo_viewer_page_begin[];
extern "C" const char posegeo_viewer_page_end[];

namespace posegeo::view {

namespace {

constexpr const char* kDataMarker = "/*POSEGEO_DATA*/";

double round7(double v) { return std::isfinite(v) ? std::round(v * 1e7) / 1e7 : 0.0; }

// An array of n values, allocated once (push_back's doubling would hold up to 3n while it grows).
Json array_of(Eigen::Index n) {
  Json a = Json::array();
  a.get_ref<Json::array_t&>().reserve(static_cast<std::size_t>(n));
  return a;
}

Json vec_json(const Eigen::Ref<const Eigen::VectorXd>& F) {
  Json a = array_of(F.size());
  for (Eigen::Index i = 0; i < F.size(); ++i) a.push_back(round7(F[i]));
  return a;
}

}  // namespace

bool page_available() {
  return std::string_view(posegeo_viewer_page_begin,
                          static_cast<std::size_t>(posegeo_viewer_page_end - posegeo_viewer_page_begin))
             .find(kDataMarker) != std::string_view::npos;
}

std::string page_missing_message() {
  return "the viewer page was not built into this posegeo (npm was missing, or `npm ci` failed, when it "
         "was built): install Node.js and npm (scripts/install-deps, or apt-get install nodejs npm), then "
         "re-run cmake and rebuild (the build bundles viewer/ with three.js; see viewer/README.md)";
}

void check_page_path(const std::string& option, const std::string& path) {
  const auto ends = [&](std::string_view tail) {
    return path.size() > tail.size() && path.compare(path.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (!ends(".html") && !ends(".htm")) throw UsageError(option + " " + path + ": expected a .html path");
  if (!page_available()) throw UsageError("view: " + page_missing_message());
}

void check_page_memory(double coordinates, const std::string& what, const std::string& file,
                       const std::string& advice) {
  check_memory(kPageBytesPerCoordinate * coordinates, what, file, 0, advice);
}

void check_embedding_memory(double n, int joints, const std::string& file, const std::string& advice) {
  const std::string rows = std::to_string(static_cast<long>(n));
  check_memory(kPageBytesPerCoordinate * n * 3 * joints + 3 * 8 * n * n,
               "the embedding of " + rows + " frames (a " + rows + " x " + rows + " matrix and its MDS)", file, 0,
               advice);
}

Json skeleton_json(const Skeleton& s) {
  // The points of F, each with the point its parent joint sits at.
  Json parents = Json::array({-1});
  for (int i = 1; i < s.points(); ++i) parents.push_back(s.joint_point[s.bones[s.point_joints[i] - 1].parent + 1]);
  return {{"joints", s.point_names()}, {"parents", std::move(parents)}, {"length_unit", s.length_unit}};
}

Json positions_json(const Eigen::Ref<const RowMatrixXd>& F) {
  Json a = array_of(F.size());
  for (Eigen::Index r = 0; r < F.rows(); ++r)
    for (Eigen::Index c = 0; c < F.cols(); ++c) a.push_back(round7(F(r, c)));
  return a;
}

RowMatrixXd motion_positions(const Skeleton& s, const Motion& m, const std::vector<int>& frames, bool pose_only) {
  RowMatrixXd F(static_cast<Eigen::Index>(frames.size()), 3 * s.points());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::VectorXd theta = m.theta.row(frames[i]).transpose();
    F.row(static_cast<Eigen::Index>(i)) =
        (pose_only ? forward_kinematics(s, theta)
                   : forward_kinematics_global(s, theta, m.root.row(frames[i]).transpose()))
            .transpose();
  }
  return F;
}

RowMatrixXd pose_positions(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas) {
  RowMatrixXd F(thetas.rows(), 3 * s.points());
  if (thetas.rows() > 0) forward_kinematics_batch(s, thetas, F);
  return F;
}

Json motion_scene(const std::vector<Actor>& actors, const std::string& title) {
  if (actors.empty()) throw UsageError("view motion: no motion to show");
  Json list = Json::array();
  for (const Actor& a : actors) {
    if (a.positions.rows() == 0) throw UsageError("view motion: " + a.label + " has no frames");
    list.push_back({{"label", a.label}, {"fps", a.fps}, {"frames", a.positions.rows()},
                    {"skeleton", a.skeleton}, {"positions", positions_json(a.positions)}});
  }
  return {{"scene", "motion"}, {"title", title.empty() ? "posegeo · motion" : title}, {"actors", std::move(list)}};
}

Json between_scene(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a,
                   const Eigen::Ref<const Eigen::VectorXd>& b, const std::string& label_a,
                   const std::string& label_b, const BetweenOptions& options) {
  const Geodesic g = geodesic(s, a, b, geodesic_options(options));
  const RowMatrixXd line = straight_line(a, b, options.segments);
  Json lengths = {{"line", g.summary.line_length}, {"geodesic", g.summary.length}, {"ratio", g.summary.ratio}};
  if (options.bound) lengths["bound"] = (forward_kinematics(s, a) - forward_kinematics(s, b)).norm();
  Json actors = Json::array();
  actors.push_back({{"label", "straight line in joint angles"}, {"curve", "line"}, {"frames", line.rows()},
                    {"length", g.summary.line_length}, {"positions", positions_json(pose_positions(s, line))}});
  actors.push_back({{"label", "geodesic"}, {"curve", "geodesic"}, {"frames", g.curve.rows()},
                    {"length", g.summary.length}, {"positions", positions_json(pose_positions(s, g.curve))}});
  return {{"scene", "between"},
          {"title", "posegeo · between two poses"},
          {"poses", {label_a, label_b}},
          {"segments", options.segments},
          {"limits", options.limits},
          {"converged", g.summary.converged},
          {"lengths", std::move(lengths)},
          {"skeleton", skeleton_json(s)},
          {"actors", std::move(actors)}};
}

namespace {
RowMatrixXd stack(const std::vector<EmbeddingGroup>& groups, long dofs) {
  long n = 0;
  for (const auto& g : groups) {
    if (g.thetas.cols() != dofs || static_cast<long>(g.frames.size()) != g.thetas.rows())
      throw UsageError("view embedding: group " + g.label + " has rows that do not match the skeleton or its frames");
    n += g.thetas.rows();
  }
  RowMatrixXd all(n, dofs);
  long at = 0;
  for (const auto& g : groups) {
    all.middleRows(at, g.thetas.rows()) = g.thetas;
    at += g.thetas.rows();
  }
  return all;
}
}  // namespace

Json embedding_scene(const Skeleton& s, const std::vector<EmbeddingGroup>& groups,
                     const Eigen::Ref<const Eigen::MatrixXd>& xy, const std::string& metric_label,
                     const std::string& title) {
  const RowMatrixXd all = stack(groups, s.dofs);
  if (all.rows() < 1) throw UsageError("view embedding: no frames");
  if (xy.rows() != all.rows() || xy.cols() < 2) throw UsageError("view embedding: the embedding must be n × 2");
  Json points = Json::array(), frames = Json::array(), glist = Json::array();
  for (Eigen::Index i = 0; i < xy.rows(); ++i) points.push_back({xy(i, 0), xy(i, 1)});
  long start = 0;
  for (const auto& g : groups) {
    glist.push_back({{"label", g.label}, {"start", start}, {"count", g.thetas.rows()}});
    start += g.thetas.rows();
    for (long f : g.frames) frames.push_back(f);
  }
  return {{"scene", "embedding"},
          {"title", title.empty() ? "posegeo · embedding" : title},
          {"metric", metric_label},
          {"skeleton", skeleton_json(s)},
          {"groups", std::move(glist)},
          {"frames", std::move(frames)},
          {"points", std::move(points)},
          {"poses", positions_json(pose_positions(s, all))}};
}

Json embedding_scene(const Skeleton& s, const std::vector<EmbeddingGroup>& groups,
                     const EmbeddingOptions& options, const std::string& title) {
  const RowMatrixXd all = stack(groups, s.dofs);
  if (all.rows() < 2) throw UsageError("view embedding: needs at least 2 frames");
  PairwiseOptions po;
  static_cast<MeasureSpec&>(po) = options;
  po.threads = options.threads;
  const Eigen::MatrixXd D = pairwise_distances(s, all, po);
  const MdsResult mds = classical_mds(D, 2);
  Json j = embedding_scene(s, groups, mds.coordinates, std::string(metric_name(options.metric)), title);
  if (options.metric == Metric::GeodesicApprox || options.metric == Metric::Geodesic) j["segments"] = options.segments;
  j["first_component_share"] = mds.first_component_share;
  return j;
}

Json neighbours_scene(const Skeleton& s, const std::vector<NeighbourQuery>& queries,
                      const std::string& metric_label, const std::string& source) {
  if (queries.empty()) throw UsageError("view neighbours: no query to show");
  Json list = Json::array();
  for (const auto& q : queries) {
    Json nbs = Json::array();
    for (const auto& n : q.neighbours)
      nbs.push_back({{"row", n.row}, {"file", n.file}, {"index", n.index}, {"distance", n.distance},
                     {"positions", vec_json(forward_kinematics(s, n.theta))}});
    list.push_back({{"label", q.label}, {"positions", vec_json(forward_kinematics(s, q.theta))},
                    {"neighbours", std::move(nbs)}});
  }
  Json j = {{"scene", "neighbours"}, {"title", "posegeo · nearest neighbours"}, {"skeleton", skeleton_json(s)}};
  if (!metric_label.empty()) j["metric"] = metric_label;
  if (!source.empty()) j["source"] = source;
  j["queries"] = std::move(list);
  return j;
}

Json scene_list(const std::vector<std::pair<std::string, Json>>& named_scenes, const std::string& title) {
  Json pages = Json::array();
  for (const auto& [name, scene] : named_scenes) pages.push_back({{"name", name}, {"data", scene}});
  return {{"scene", "pages"}, {"title", title}, {"pages", std::move(pages)}};
}

namespace {

// The JSON text straight into the page's file, '<' as \u003c: inside <script> '<' only occurs
// in strings, where \u003c reads the same and no "</script>" can end the element early.
class PageText final : public nlohmann::detail::output_adapter_protocol<char> {
 public:
  PageText(OutputFiles& files, std::size_t i) : files_(files), i_(i) { buf_.reserve(kChunk + 8); }
  void write_character(char c) override { put(c); }
  void write_characters(const char* s, std::size_t n) override {
    for (std::size_t k = 0; k < n; ++k) put(s[k]);
  }
  void flush() {
    files_.write(i_, buf_);
    buf_.clear();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 16;
  void put(char c) {
    if (c == '<') buf_ += "\\u003c";
    else buf_ += c;
    if (buf_.size() >= kChunk) flush();
  }
  OutputFiles& files_;
  std::size_t i_;
  std::string buf_;
};

}  // namespace

void write_page(const std::string& path, const Json& data) {
  if (!page_available()) throw UsageError(page_missing_message());
  const std::string_view page(posegeo_viewer_page_begin,
                              static_cast<std::size_t>(posegeo_viewer_page_end - posegeo_viewer_page_begin));
  const std::size_t at = page.find(kDataMarker);
  OutputFiles files;
  const std::size_t i = files.open(path);
  files.write(i, page.substr(0, at));
  const auto text = std::make_shared<PageText>(files, i);
  // As Json::dump(-1, ' ', false, replace) would: compact, UTF-8, bad bytes as U+FFFD.
  nlohmann::detail::serializer<Json>(text, ' ', Json::error_handler_t::replace).dump(data, false, false, 0);
  text->flush();
  files.write(i, page.substr(at + std::string_view(kDataMarker).size()));
  files.publish();
}

}  // namespace posegeo::view
