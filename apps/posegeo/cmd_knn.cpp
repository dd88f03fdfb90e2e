// posegeo knn: exact k nearest neighbours of poses (or every database row: a
// k-NN graph) among the selected frames of many motions (knn.hpp).
#include <charconv>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>

#include "cluster.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "measure_args.hpp"
#include "posegeo/dataset/data_path.hpp"
#include "posegeo/dataset/knn_files.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/search/knn.hpp"
#include "posegeo/core/limits.hpp"
#include "posegeo/core/pose_ref.hpp"
#include "posegeo/dataset/pose_set.hpp"
#include "progress.hpp"

namespace posegeo::cli {

namespace {

struct KnnArgs {
  LoadArgs load;
  FrameArgs frames;
  MeasureArgs measure;
  std::string out;
  std::vector<std::string> motions, queries;
  int k = 10, threads = 0;
  long window = -1;
  bool json = false, exclude_trial = false;
};

// Labels and descriptions of the CMU manifest, by trial; empty where there is none.
std::map<std::string, ManifestEntry> manifest_by_trial() {
  std::map<std::string, ManifestEntry> out;
  try {
    for (ManifestEntry& e : read_manifest(find_data_dir())) out.emplace(e.trial, std::move(e));
  } catch (const std::exception&) {
  }
  return out;
}

std::string canonical(const std::string& path) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : p.string();
}

// Manifest labels are free text: a TAB or line break in one becomes a space.
std::string tsv_field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

void run_knn(const KnnArgs& args) {
  const Metric metric = one_metric(args.measure);
  const MeasureSpec spec = measure_spec(args.measure, metric);
  if (args.exclude_trial && args.window >= 0) throw UsageError("give --exclude-trial or --exclude-window, not both");
  const KnnPaths paths = knn_paths(args.out);
  const std::string &f_idx = paths.indices, &f_dist = paths.distances, &f_rows = paths.rows;
  for (const std::string& m : args.motions) check_tsv_field(m, "file name");  // before any work
  {
    std::vector<std::string> inputs = args.motions;
    inputs.insert(inputs.end(), args.queries.begin(), args.queries.end());
    check_outputs({f_idx, f_dist, f_rows}, inputs, args.load);
  }

  // The database: the library's one loading path, rows numbered as `matrix` numbers them.
  const FrameSelection selection = frame_selection(args.frames);
  MotionLoader loader = make_loader(args.load);
  PoseSet db = load_pose_set(loader, args.motions, selection, resolve_threads(args.threads));
  const Skeleton& s = *db.model;
  const auto manifest = manifest_by_trial();
  for (std::size_t m = 0; m < db.trials.size(); ++m) {
    const auto it = manifest.find(db.trials[m]);
    if (it != manifest.end()) db.labels[m] = tsv_field(it->second.label);
  }
  std::map<std::string, std::size_t> motion_of;  // canonical path -> database motion
  for (std::size_t k = 0; k < args.motions.size(); ++k) motion_of.emplace(canonical(args.motions[k]), k);

  KnnOptions o;
  static_cast<MeasureSpec&>(o) = spec;  // the whole measure, as `matrix` takes it
  o.k = args.k;
  o.threads = resolve_threads(args.threads);
  const bool exclude = args.exclude_trial || args.window >= 0;
  o.window = args.exclude_trial ? -1 : args.window;
  if (exclude)
    for (const PoseRow& r : db.rows) {
      o.groups.push_back(static_cast<std::int64_t>(r.motion));
      o.frames.push_back(r.frame);
    }

  // Queries: FILE@INDEX poses, or whole motions (their frames selected as the database's).
  struct Query {
    std::string file;
    int index;
  };
  std::vector<Query> qlabels;
  RowMatrixXd qthetas(0, s.dofs);
  for (const std::string& text : args.queries) {
    const bool pose = text.find('@') != std::string::npos;
    const std::string file = pose ? parse_pose_ref(text).file : text;
    RowMatrixXd add;
    std::vector<int> idx;
    if (pose) {
      const auto [m, i] = loader.frame(text);
      add = m->theta.row(i);
      idx.push_back(i);
    } else {
      const PoseSet one = load_pose_set(loader, {text}, selection, 1);
      add = one.theta;
      for (const PoseRow& r : one.rows) idx.push_back(r.frame);
    }
    const auto own = motion_of.find(canonical(file));
    for (int i : idx) {
      qlabels.push_back({file, i});
      if (exclude) {
        // A query from a motion outside the database excludes nothing.
        o.query_groups.push_back(own != motion_of.end() ? static_cast<std::int64_t>(own->second) : -1);
        o.query_frames.push_back(i);
      }
    }
    const Eigen::Index at = qthetas.rows();
    qthetas.conservativeResize(at + add.rows(), Eigen::NoChange);
    qthetas.bottomRows(add.rows()) = add;
  }
  const bool graph = args.queries.empty();
  const std::size_t nq = graph ? db.rows.size() : static_cast<std::size_t>(qthetas.rows());

  // The results, queries x k indices and distances (8 bytes each), within the limit;
  // a k past the rows is the library's usage error, before anything is allocated.
  if (static_cast<std::size_t>(args.k) <= db.rows.size() - (graph ? 1 : 0))
    check_memory(16.0 * static_cast<double>(nq) * args.k,
                 "the " + std::to_string(nq) + " x " + std::to_string(args.k) + " result", "");
  Progress progress("knn " + std::string(metric_name(metric)), nq);
  o.progress = [&](std::size_t done, std::size_t) { progress.update(done); };
  const auto t0 = std::chrono::steady_clock::now();
  const KnnResult r = in_job()  ? job_knn(s, db.theta, graph ? nullptr : &qthetas, o)  // under mpirun (cluster.hpp)
                      : graph ? knn_graph(s, db.theta, o)
                              : knn_search(s, db.theta, qthetas, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();

  {
    std::vector<std::string> inputs = args.motions;
    inputs.insert(inputs.begin(), s.source);
    require_finite(r.distances, "a k-NN distance", inputs);
  }
  if (writes_outputs()) write_knn_files(args.out, r.indices, r.distances, row_labels(db));

  Json out = {{"queries", nq},
              {"k", args.k},
              {"metric", metric_name(metric)},
              {"pairs_evaluated", r.pairs_evaluated},
              {"pairs_total", r.pairs_total},
              {"seconds", seconds},
              {"n", db.rows.size()},
              {"segments", spec.segments},
              {"regularization", spec.geodesic.regularization},
              {"threads", o.threads},
              {"ranks", ranks()},
              {"indices", f_idx},
              {"distances", f_dist},
              {"rows", f_rows}};
  // The exact geodesic's solves that were evaluated, by status (one process: a rank counts its own).
  if (metric == Metric::Geodesic && !in_job()) out["geodesic_status_counts"] = r.geodesic_status_counts;
  if (args.json) {
    print_json(out);
    return;
  }
  std::printf("%zu queries, k = %d, %s over %zu rows: %zu of %zu pairs evaluated (%.3g %%) in %.3g s\n", nq, args.k,
              std::string(metric_name(metric)).c_str(), db.rows.size(), r.pairs_evaluated, r.pairs_total,
              r.pairs_total ? 100.0 * static_cast<double>(r.pairs_evaluated) / static_cast<double>(r.pairs_total) : 0.0,
              seconds);
  const std::size_t show = std::min<std::size_t>(nq, 3);
  for (std::size_t q = 0; q < show; ++q) {
    const std::string qfile = graph ? args.motions[db.rows[q].motion] : qlabels[q].file;
    const int qindex = graph ? db.rows[q].frame : qlabels[q].index;
    std::printf("\nquery %zu: %s@%d\n%4s  %-8s %6s %8s  %-28s %s\n", q, trial_name(qfile).c_str(), qindex, "rank",
                "trial", "frame", "time/s", "description", "distance");
    for (Eigen::Index i = 0; i < r.indices.cols(); ++i) {
      const PoseRow& row = db.rows[static_cast<std::size_t>(r.indices(static_cast<Eigen::Index>(q), i))];
      const auto it = manifest.find(db.trials[row.motion]);
      std::string desc = it != manifest.end() ? it->second.description : "";
      if (desc.size() > 28) desc = desc.substr(0, 25) + "...";
      std::printf("%4lld  %-8s %6d %8.3f  %-28s %.6f\n", static_cast<long long>(i + 1),
                  db.trials[row.motion].c_str(), row.frame, row.time,
                  desc.c_str(), r.distances(static_cast<Eigen::Index>(q), i));
    }
  }
  std::printf("\nwrote %s, %s, %s\n", f_idx.c_str(), f_dist.c_str(), f_rows.c_str());
}

}  // namespace

void add_knn(CLI::App& app) {
  auto a = std::make_shared<KnnArgs>();
  auto* cmd = app.add_subcommand("knn", "Exact k nearest neighbours / k-NN graph over the frames of motions (.npy)");
  add_load_options(cmd, a->load);
  cmd->add_option("motions", a->motions, "Database motion files (.amc, .amc.gz, .bvh)")->required();
  cmd->add_option("--query", a->queries,
                  "Query poses FILE@INDEX, or whole motions FILE (frames selected as the database's); "
                  "default: every database row (k-NN graph)")
      ->expected(1, -1);
  cmd->add_option("--k", a->k, "Neighbours per query")->required()->check(CLI::PositiveNumber);
  add_measure_options(cmd, a->measure, Metrics::One);
  auto* trial = cmd->add_flag("--exclude-trial", a->exclude_trial, "No neighbours from the query's own motion");
  cmd->add_option("--exclude-window", a->window,
                  "No neighbours within +-W frames (source frame indices) of the query in its own motion")
      ->check(non_negative())
      ->excludes(trial);
  add_frame_options(cmd, a->frames);
  cmd->add_option("--out", a->out, "Output prefix: PREFIX.indices.npy, PREFIX.distances.npy, PREFIX.rows.tsv")
      ->required();
  add_threads_option(cmd, a->threads);
  add_json_option(cmd, a->json);
  cmd->callback([a] { as_job([&] { run_knn(*a); }); });
}

}  // namespace posegeo::cli
