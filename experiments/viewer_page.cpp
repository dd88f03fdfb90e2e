// OUT/viewer.html of `posegeo reproduce` (issue 14): the §3.1 pairs (smallest, median and
// largest ratio) as line-vs-geodesic scenes, and the two persons' MDS embeddings (§3.2) with
// the coordinates the experiment computed. Built from results.json's entries and the same
// deterministic selections, so the experiments themselves are untouched.
#include <algorithm>
#include <fstream>
#include <numeric>

#include "experiments.hpp"
#include "view/view.hpp"  // private (src/): the scene data is JSON

namespace posegeo::experiments {

namespace {

int row_of_trial(const DataSet& data, const std::string& trial) {
  for (int r = 0; r < data.size(); ++r)
    if (data.entry(r).trial == trial) return r;
  return -1;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

nlohmann::json write_viewer_page(Context& ctx, const nlohmann::json& results, const std::string& out_dir) {
  if (!view::page_available()) return skipped(view::page_missing_message());
  DataSet& data = *ctx.data;
  std::vector<std::pair<std::string, view::Json>> pages;

  const nlohmann::json& ratio = results.value("ratio", nlohmann::json::object());
  if (ratio.contains("frame_pairs") && ratio.contains("ratios") && ratio.contains("trial")) {
    const int row = row_of_trial(data, ratio["trial"].get<std::string>());
    const std::vector<double> r = ratio["ratios"].get<std::vector<double>>();
    if (row >= 0 && !r.empty()) {
      data.load({row}, ctx.threads);
      const Motion& m = data.motion(row);
      const Skeleton& s = data.skeleton_of(row);
      std::vector<std::size_t> order(r.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return r[a] < r[b]; });
      const std::pair<const char*, std::size_t> picks[] = {
          {"smallest", order.front()}, {"median", order[order.size() / 2]}, {"largest", order.back()}};
      view::BetweenOptions o;
      o.segments = ratio.value("segments", 10);
      for (const auto& [what, k] : picks) {
        const int a = ratio["frame_pairs"][k][0].get<int>(), b = ratio["frame_pairs"][k][1].get<int>();
        const std::string trial = data.entry(row).trial;
        pages.emplace_back("§3.1 " + std::string(what) + " ratio: " + trial + " frames " + std::to_string(a) + " → " +
                               std::to_string(b),
                           view::between_scene(s, m.theta.row(a).transpose(), m.theta.row(b).transpose(),
                                               trial + "@" + std::to_string(a), trial + "@" + std::to_string(b), o));
      }
    }
  }

  const nlohmann::json& two = results.value("mds_two_persons", nlohmann::json::object());
  const nlohmann::json fig = read_json(ctx.figures_data_dir + "/fig4ab.json");
  if (two.contains("stride") && fig.is_object()) {
    const TwoPersonsSelection sel = select_two_persons(data.manifest(), ctx.options.seed);
    if (sel.skipped.empty()) {
      const FrameSet set = frame_set_with_stride(ctx, sel.rows, {0, 1}, two["stride"].get<int>());
      std::vector<view::EmbeddingGroup> groups;
      for (int t = 0; t < set.trials(); ++t) {
        view::EmbeddingGroup g;
        const ManifestEntry& e = data.entry(set.rows[t]);
        g.label = "subject " + e.subject + ", " + e.trial;
        g.thetas = set.theta.middleRows(set.begin[t], set.begin[t + 1] - set.begin[t]);
        for (int f = set.begin[t]; f < set.begin[t + 1]; ++f) g.frames.push_back(set.frame_index[f]);
        groups.push_back(std::move(g));
      }
      for (const char* metric : {"angle", "geodesic-approx"}) {
        if (!fig.contains(metric)) continue;
        const auto& c = fig[metric]["coordinates"];
        Eigen::MatrixXd xy(static_cast<Eigen::Index>(c.size()), 2);
        for (std::size_t i = 0; i < c.size(); ++i) xy.row(static_cast<Eigen::Index>(i)) << c[i][0].get<double>(), c[i][1].get<double>();
        if (xy.rows() != set.frames()) continue;
        pages.emplace_back(std::string("§3.2 two persons' walks, MDS under ") + metric,
                           view::embedding_scene(*ctx.reference, groups, xy, metric));
      }
    }
  }
  if (pages.empty()) return skipped("no §3.1 or §3.2 results to show");
  view::write_page(out_dir + "/viewer.html",
                   view::scene_list(pages, "posegeo reproduce · " + std::to_string(pages.size()) + " scenes"));
  nlohmann::json names = nlohmann::json::array();
  for (const auto& p : pages) names.push_back(p.first);
  return {{"page", "viewer.html"}, {"scenes", names}};
}

}  // namespace posegeo::experiments
