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

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/data_path.hpp"
#include "posegeo/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/knn.hpp"
#include "posegeo/pose_ref.hpp"
#include "progress.hpp"

namespace posegeo::cli {

namespace {

struct KnnArgs {
  std::string asf, metric, frames, out;
  std::vector<std::string> motions, queries;
  int k = 10, segments = 10, stride = 0, threads = 0;
  long window = -1;
  double fps = 0, source_fps = 120;
  bool limits = false, json = false, exclude_trial = false;
};

// One database row: motion (index into the file list) and frame index.
struct Row {
  std::size_t motion;
  int index;
};

struct Database {
  RowMatrixXd thetas;
  std::vector<Row> rows;
};

// "A:B", "A:" or ":B" -> [A, B) (as matrix --frames).
std::pair<long, long> parse_range(const std::string& text) {
  auto colon = text.find(':');
  auto bad = [&] { return UsageError("--frames: '" + text + "' is not a range A:B of 0-based indices"); };
  if (colon == std::string::npos) throw bad();
  auto number = [&](std::string_view s, long fallback) {
    if (s.empty()) return fallback;
    long v = -1;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0) throw bad();
    return v;
  };
  std::string_view all(text);
  long a = number(all.substr(0, colon), 0);
  long b = number(all.substr(colon + 1), std::numeric_limits<long>::max());
  if (b < a) throw bad();
  return {a, b};
}

// The selected frames of `motions` in order, as `matrix` selects and numbers its
// rows. (Mirrors cmd_matrix.cpp; to be replaced by the library's loading type.)
Database load_rows(MotionSet& set, const std::vector<std::string>& motions, const std::string& frames, double fps,
                   int stride) {
  long begin = 0, end = std::numeric_limits<long>::max();
  if (!frames.empty()) std::tie(begin, end) = parse_range(frames);
  const Skeleton& s = set.skeleton(motions.front());
  Database db;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const Motion& m = set.motion(motions[k]);
    if (begin >= m.frames())
      throw UsageError("--frames " + frames + ": start is past the end of " + motions[k] + " (" +
                       std::to_string(m.frames()) + " frames)");
    int step = stride > 0 ? stride : fps > 0 ? fps_step(m.fps, fps) : 1;
    for (int i : select_frames(m.frames(), static_cast<int>(begin), static_cast<int>(std::min<long>(end, m.frames())),
                               step))
      db.rows.push_back({k, i});
  }
  db.thetas.resize(static_cast<Eigen::Index>(db.rows.size()), s.dofs);
  for (std::size_t r = 0; r < db.rows.size(); ++r)
    db.thetas.row(static_cast<Eigen::Index>(r)) = set.motion(motions[db.rows[r].motion]).theta.row(db.rows[r].index);
  return db;
}

// "16_35" from ".../16_35.amc.gz".
std::string trial_name(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* ext : {".gz", ".amc", ".bvh", ".AMC", ".BVH"})
    if (name.size() > std::strlen(ext) && name.compare(name.size() - std::strlen(ext), std::strlen(ext), ext) == 0)
      name.resize(name.size() - std::strlen(ext));
  return name;
}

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

std::string tsv_field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

void run_knn(const KnnArgs& args) {
  const Metric metric = parse_metric(args.metric);
  if (args.fps > 0 && args.stride > 0) throw UsageError("give --fps or --stride, not both");
  if (args.exclude_trial && args.window >= 0) throw UsageError("give --exclude-trial or --exclude-window, not both");
  const std::string f_idx = args.out + ".indices.npy", f_dist = args.out + ".distances.npy",
                    f_rows = args.out + ".rows.tsv";
  for (const auto& f : {f_idx, f_dist, f_rows}) check_output_path(f);

  MotionSet set(args.asf, args.source_fps);
  const Skeleton& s = set.skeleton(args.motions.front());
  const Database db = load_rows(set, args.motions, args.frames, args.fps, args.stride);
  std::map<std::string, std::size_t> motion_of;  // canonical path -> database motion
  for (std::size_t k = 0; k < args.motions.size(); ++k) motion_of.emplace(canonical(args.motions[k]), k);

  KnnOptions o;
  o.k = args.k;
  o.metric = metric;
  o.segments = args.segments;
  o.limits = args.limits;
  o.threads = resolve_threads(args.threads);
  const bool exclude = args.exclude_trial || args.window >= 0;
  o.window = args.exclude_trial ? -1 : args.window;
  if (exclude)
    for (const Row& r : db.rows) {
      o.groups.push_back(static_cast<std::int64_t>(r.motion));
      o.frames.push_back(r.index);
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
      add = set.pose(text).transpose();
      idx.push_back(static_cast<int>(parse_pose_ref(text).index));
    } else {
      const Database one = load_rows(set, {text}, args.frames, args.fps, args.stride);
      add = one.thetas;
      for (const Row& r : one.rows) idx.push_back(r.index);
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

  Progress progress("knn " + std::string(metric_name(metric)), nq);
  o.progress = [&](std::size_t done, std::size_t) { progress.update(done); };
  const auto t0 = std::chrono::steady_clock::now();
  const KnnResult r = graph ? knn_graph(s, db.thetas, o) : knn_search(s, db.thetas, qthetas, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();

  const auto manifest = manifest_by_trial();
  auto row_trial = [&](std::size_t m) { return trial_name(args.motions[m]); };
  std::string tsv = "row\tfile\tindex\ttime\ttrial\tlabel\n";
  for (std::size_t i = 0; i < db.rows.size(); ++i) {
    const Row& row = db.rows[i];
    const auto it = manifest.find(row_trial(row.motion));
    char time[32];
    std::snprintf(time, sizeof time, "%.6g", row.index / set.motion(args.motions[row.motion]).fps);
    tsv += std::to_string(i) + "\t" + tsv_field(args.motions[row.motion]) + "\t" + std::to_string(row.index) + "\t" +
           time + "\t" + tsv_field(row_trial(row.motion)) + "\t" +
           (it != manifest.end() ? tsv_field(it->second.label) : "") + "\n";
  }
  write_files_atomic({{f_idx, npy_bytes(r.indices)}, {f_dist, npy_bytes(r.distances)}, {f_rows, tsv}});

  Json out = {{"queries", nq},
              {"k", args.k},
              {"metric", metric_name(metric)},
              {"pairs_evaluated", r.pairs_evaluated},
              {"pairs_total", r.pairs_total},
              {"seconds", seconds},
              {"n", db.rows.size()},
              {"segments", args.segments},
              {"threads", o.threads},
              {"indices", f_idx},
              {"distances", f_dist},
              {"rows", f_rows}};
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
    const int qindex = graph ? db.rows[q].index : qlabels[q].index;
    std::printf("\nquery %zu: %s@%d\n%4s  %-8s %6s %8s  %-28s %s\n", q, trial_name(qfile).c_str(), qindex, "rank",
                "trial", "frame", "time/s", "description", "distance");
    for (Eigen::Index i = 0; i < r.indices.cols(); ++i) {
      const Row& row = db.rows[static_cast<std::size_t>(r.indices(static_cast<Eigen::Index>(q), i))];
      const auto it = manifest.find(row_trial(row.motion));
      std::string desc = it != manifest.end() ? it->second.description : "";
      if (desc.size() > 28) desc = desc.substr(0, 25) + "...";
      std::printf("%4lld  %-8s %6d %8.3f  %-28s %.6f\n", static_cast<long long>(i + 1),
                  row_trial(row.motion).c_str(), row.index, row.index / set.motion(args.motions[row.motion]).fps,
                  desc.c_str(), r.distances(static_cast<Eigen::Index>(q), i));
    }
  }
  std::printf("\nwrote %s, %s, %s\n", f_idx.c_str(), f_dist.c_str(), f_rows.c_str());
}

}  // namespace

void add_knn(CLI::App& app) {
  auto a = std::make_shared<KnnArgs>();
  auto* cmd = app.add_subcommand("knn", "Exact k nearest neighbours / k-NN graph over the frames of motions (.npy)");
  cmd->add_option("--asf", a->asf, "Reference skeleton (default: the .asf beside the first motion)");
  cmd->add_option("motions", a->motions, "Database motion files (.amc, .amc.gz, .bvh)")->required();
  cmd->add_option("--query", a->queries,
                  "Query poses FILE@INDEX, or whole motions FILE (frames selected as the database's); "
                  "default: every database row (k-NN graph)")
      ->expected(1, -1);
  cmd->add_option("--k", a->k, "Neighbours per query")->required()->check(CLI::PositiveNumber);
  cmd->add_option("--metric", a->metric, "angle, position, spheres, geodesic-approx or geodesic")->required();
  add_segments_option(cmd, a->segments);
  auto* trial = cmd->add_flag("--exclude-trial", a->exclude_trial, "No neighbours from the query's own motion");
  cmd->add_option("--exclude-window", a->window,
                  "No neighbours within +-W frames (source frame indices) of the query in its own motion")
      ->check(CLI::NonNegativeNumber)
      ->excludes(trial);
  cmd->add_option("--frames", a->frames, "Keep 0-based indices A <= i < B of each motion (A:B)");
  auto* fps = cmd->add_option("--fps", a->fps, "Down-sample to this rate (every source_fps/F-th frame)")
                  ->check(CLI::PositiveNumber);
  cmd->add_option("--stride", a->stride, "Keep every K-th frame")->check(CLI::PositiveNumber)->excludes(fps);
  cmd->add_option("--source-fps", a->source_fps, "Frame rate of AMC files (default 120)");
  cmd->add_option("--out", a->out, "Output prefix: PREFIX.indices.npy, PREFIX.distances.npy, PREFIX.rows.tsv")
      ->required();
  cmd->add_flag("--limits", a->limits, "Geodesic inside the ASF joint limits");
  add_threads_option(cmd, a->threads);
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->callback([a] { run_knn(*a); });
}

}  // namespace posegeo::cli
