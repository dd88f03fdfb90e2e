// posegeo view: one self-contained HTML page (three.js bundled from viewer/) showing motions,
// the line and the geodesic between two poses, an MDS embedding, or knn neighbours.
// This file only gathers the data (src/view/view.hpp); the page's code is viewer/src.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "measure_args.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/core/pose_ref.hpp"
#include "view/view.hpp"  // the viewer layer's scene data is JSON: private (src/, posegeo_internal)

namespace posegeo::cli {

namespace {

struct ViewArgs {
  LoadArgs load;
  MeasureArgs measure;  // between, embedding
  std::string out, metric, knn, show, title;  // metric: neighbours' label
  FrameArgs frames;  // motion, embedding: the shared --frames/--fps/--stride
  std::vector<std::string> inputs, queries;
  int threads = 0, max_queries = 50;
  bool pose_only = false, json = false;
};

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

void check_out(const ViewArgs& a) {
  view::check_page_path("--out", a.out);
  std::vector<std::string> inputs = a.inputs;
  inputs.insert(inputs.end(), a.queries.begin(), a.queries.end());
  if (!a.knn.empty())
    for (const char* ext : {".indices.npy", ".distances.npy", ".rows.tsv"}) inputs.push_back(a.knn + ext);
  check_outputs({a.out}, inputs, a.load);
}

FrameSelection selection_of(const ViewArgs& a) { return frame_selection(a.frames); }

void finish(const ViewArgs& a, view::Json& data, view::Json summary) {  // data by reference: no copy
  if (!a.title.empty()) data["title"] = a.title;
  view::write_page(a.out, data);
  summary["out"] = a.out;
  summary["bytes"] = static_cast<long>(std::filesystem::file_size(a.out));
  if (a.json) {
    print_json(summary);
    return;
  }
  std::cout << "wrote the " << summary["scene"].get<std::string>() << " scene to " << a.out
            << " (open it in a browser; #frame=K shows frame K)\n";
}

void run_motion(const ViewArgs& a) {
  check_out(a);
  const FrameSelection sel = selection_of(a);
  std::vector<view::Actor> actors;
  long frames = 0;
  double coordinates = 0;
  for (const auto& path : a.inputs) {
    // Each motion on its own model (any format) unless --asf names another; a BVH is drawn on
    // its own hierarchy.
    LoadArgs own = a.load;
    if (is_bvh_path(path)) own.asf.clear();
    MotionLoader loader = make_loader(own);
    const Skeleton& s = loader.model(path);
    const Motion& m = loader.motion(path);
    const std::vector<int> idx = sel.apply(m.frames(), m.fps, path);
    frames += static_cast<long>(idx.size());
    coordinates += static_cast<double>(idx.size()) * 3 * s.points();
    view::check_page_memory(coordinates, "the page of " + std::to_string(frames) + " frames", path,
                            "or keep fewer frames with --stride K");
    // Played at the rate of the frames kept (--fps and --stride keep evenly spaced ones).
    const double step = idx.size() >= 2 ? static_cast<double>(idx[1] - idx[0]) : 1.0;
    actors.push_back({base_name(path), m.fps / step, view::skeleton_json(s),
                      view::motion_positions(s, m, idx, a.pose_only)});
  }
  view::Json data = view::motion_scene(actors);
  actors.clear();  // the positions are in `data` now
  finish(a, data, {{"scene", "motion"}, {"motions", a.inputs.size()}, {"frames", frames}});
}

void run_between(const ViewArgs& a) {
  check_out(a);
  if (a.inputs.size() != 2) throw UsageError("view between: expected two poses, FILE@INDEX FILE@INDEX");
  MotionLoader loader = make_loader(a.load);
  const Skeleton& s = loader.model(parse_pose_ref(a.inputs[0]).file);
  const Eigen::VectorXd p = loader.pose(a.inputs[0]), q = loader.pose(a.inputs[1]);
  view::BetweenOptions o;
  static_cast<MeasureSpec&>(o) = geodesic_spec(a.measure);
  view::check_page_memory(2.0 * (o.segments + 1) * 3 * s.points(),
                          "the page of two curves of " + std::to_string(o.segments) + " segments", s.source,
                          "or use fewer --segments");
  view::Json data = view::between_scene(s, p, q, base_name(a.inputs[0]), base_name(a.inputs[1]), o);
  const auto& L = data["lengths"];
  finish(a, data, {{"scene", "between"}, {"segments", o.segments}, {"length_line", L["line"]},
                   {"length_geodesic", L["geodesic"]}, {"ratio", L["ratio"]}, {"bound", L["bound"]}});
}

void run_embedding(const ViewArgs& a) {
  check_out(a);
  MotionLoader loader = make_loader(a.load);
  const Skeleton& s = loader.model(a.inputs.front());
  const FrameSelection sel = selection_of(a);
  std::vector<view::EmbeddingGroup> groups;
  long n = 0;
  for (const auto& path : a.inputs) {
    const Motion& m = loader.motion(path);
    view::EmbeddingGroup g;
    g.label = base_name(path);
    const std::vector<int> idx = sel.apply(m.frames(), m.fps, path);
    // The same count as `matrix`'s (and MDS's copies), before any matrix is built.
    view::check_embedding_memory(static_cast<double>(n) + static_cast<double>(idx.size()), s.points(), path,
                                 "or keep fewer frames with --fps F or --stride K");
    g.thetas.resize(static_cast<long>(idx.size()), s.dofs);
    for (std::size_t i = 0; i < idx.size(); ++i) {
      g.thetas.row(static_cast<long>(i)) = m.theta.row(idx[i]);
      g.frames.push_back(idx[i]);
    }
    n += g.thetas.rows();
    groups.push_back(std::move(g));
  }
  view::EmbeddingOptions o;
  static_cast<MeasureSpec&>(o) = measure_spec(a.measure, one_metric(a.measure));
  o.threads = resolve_threads(a.threads);
  view::Json data = view::embedding_scene(s, groups, o);
  finish(a, data, {{"scene", "embedding"}, {"metric", metric_name(o.metric)}, {"points", n},
                   {"first_component_share", data["first_component_share"]}});
}

std::vector<long> parse_show(const std::string& text, long count, int max_queries) {
  std::vector<long> out;
  if (text.empty()) {
    for (long i = 0; i < std::min<long>(count, max_queries); ++i) out.push_back(i);
    return out;
  }
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t comma = text.find(',', pos);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = text.substr(pos, comma - pos);
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || v < 0)
      throw UsageError("--show: '" + item + "' is not a query number (expected e.g. 0,5,9)");
    if (v >= count)
      throw UsageError("--show: query " + item + " is past the last query (" + std::to_string(count) + " queries)");
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

void run_neighbours(const ViewArgs& a) {
  check_out(a);
  const KnnFiles k = read_knn_files(a.knn);  // rows' files come back usable from here
  if (k.rows.empty()) throw InputError(a.knn + ".rows.tsv", 0, "no database rows");
  const long q = k.indices.rows();
  if (!a.queries.empty() && static_cast<long>(a.queries.size()) != q)
    throw UsageError("view neighbours: " + std::to_string(a.queries.size()) + " --query poses given, but " + a.knn +
                     ".indices.npy has " + std::to_string(q) + " queries");
  if (a.queries.empty() && q > static_cast<long>(k.rows.size()))
    throw InputError(a.knn + ".indices.npy", 0,
                     std::to_string(q) + " queries but " + std::to_string(k.rows.size()) +
                         " database rows: give the queries' poses with --query");
  MotionLoader loader = make_loader(a.load);
  const Skeleton& s = loader.model(k.rows.front().file);
  const std::vector<long> shown = parse_show(a.show, q, a.max_queries);
  view::check_page_memory(static_cast<double>(shown.size()) * static_cast<double>(k.indices.cols() + 1) * 3 *
                              s.points(),
                          "the page of " + std::to_string(shown.size()) + " queries and their neighbours",
                          a.knn + ".indices.npy", "or show fewer queries with --show or --max-queries");
  RowMatrixXd query_thetas;
  std::vector<std::string> query_labels;
  if (!a.queries.empty()) {
    query_thetas.resize(q, s.dofs);
    for (long i = 0; i < q; ++i) {
      query_thetas.row(i) = loader.pose(a.queries[static_cast<std::size_t>(i)]).transpose();
      query_labels.push_back(base_name(a.queries[static_cast<std::size_t>(i)]));
    }
  }
  const std::vector<view::NeighbourQuery> queries =
      view::neighbour_queries(k, loader, shown, query_thetas, query_labels);
  view::Json data = view::neighbours_scene(s, queries, a.metric, a.knn);
  finish(a, data, {{"scene", "neighbours"}, {"queries", queries.size()}, {"k", k.indices.cols()}});
}

CLI::App* common(CLI::App* cmd, const std::shared_ptr<ViewArgs>& a) {
  add_load_options(cmd, a->load);
  cmd->add_option("--out", a->out, "Output page (.html), self-contained")->required();
  cmd->add_option("--title", a->title, "Title shown at the top of the page");
  add_json_option(cmd, a->json);
  return cmd;
}

}  // namespace

void add_view(CLI::App& app) {
  auto* view = app.add_subcommand("view", "Write a self-contained HTML viewer (three.js) of motions, geodesics, "
                                          "embeddings or neighbours");
  view->require_subcommand(1);
  {
    auto a = std::make_shared<ViewArgs>();
    auto* cmd = common(view->add_subcommand("motion", "Motions as animated skeletons"), a);
    cmd->add_option("motions", a->inputs, "Motion files (.amc, .amc.gz with an ASF; .bvh)")->required();
    add_frame_options(cmd, a->frames);
    cmd->add_flag("--pose-only", a->pose_only, "Root at the origin, unrotated (default: global, as fk --global)");
    cmd->callback([a] { run_motion(*a); });
  }
  {
    auto a = std::make_shared<ViewArgs>();
    auto* cmd = common(view->add_subcommand("between", "The straight line in angles and the geodesic between two poses"), a);
    cmd->add_option("poses", a->inputs, "Two poses, FILE@INDEX FILE@INDEX")->required()->expected(2);
    add_measure_options(cmd, a->measure, Metrics::None);
    cmd->callback([a] { run_between(*a); });
  }
  {
    auto a = std::make_shared<ViewArgs>();
    auto* cmd = common(view->add_subcommand("embedding", "2-D classical MDS of frames under a measure"), a);
    cmd->add_option("motions", a->inputs, "Motion files (.amc, .amc.gz, .bvh)")->required();
    add_measure_options(cmd, a->measure, Metrics::One, "geodesic-approx");
    add_frame_options(cmd, a->frames);  // (default --fps 12, unless --stride)
    add_threads_option(cmd, a->threads);
    cmd->callback([a] {
      if (!a->frames.fps && !a->frames.stride) a->frames.fps = 12;
      run_embedding(*a);
    });
  }
  {
    auto a = std::make_shared<ViewArgs>();
    auto* cmd = common(view->add_subcommand("neighbours", "Queries and their k nearest frames, from `posegeo knn` files"), a);
    cmd->add_option("--knn", a->knn, "PREFIX of knn's PREFIX.indices.npy, PREFIX.distances.npy, PREFIX.rows.tsv")
        ->required();
    cmd->add_option("--query", a->queries, "The query poses knn was given (default: the database rows)");
    cmd->add_option("--show", a->show, "Comma list of query numbers to show (default: the first --max-queries)");
    cmd->add_option("--max-queries", a->max_queries, "At most this many queries by default (50)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--metric", a->metric, "The measure knn used (a label for the page)");
    cmd->callback([a] { run_neighbours(*a); });
  }
}

}  // namespace posegeo::cli
