// posegeo::reproduce: runs every experiment in order, collects results.json,
// draws the figures and writes the report.
#include "posegeo/experiments/reproduce.hpp"

#include <chrono>
#include <filesystem>
#include <sstream>

#include "experiments.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/measures/measures.hpp"

namespace posegeo {

std::string reproduce(const ReproduceOptions& options) {
  namespace fs = std::filesystem;
  using experiments::Context;
  using experiments::DataSet;
  const auto start = std::chrono::steady_clock::now();
  if (options.data_dir.empty()) throw UsageError("reproduce: no data folder given");
  if (options.out_dir.empty()) throw UsageError("reproduce: no output folder given");

  Context ctx;
  ctx.options = options;
  ctx.threads = experiments::resolve_threads(options.threads);
  DataSet data(options.data_dir);
  if (data.size() == 0) throw InputError(options.data_dir + "/manifest.tsv", 0, "lists no trials");
  ctx.data = &data;

  const std::string out = options.out_dir;
  ctx.figures_data_dir = out + "/figures-data";
  std::error_code ec;
  for (const std::string& d : {out, out + "/figures", ctx.figures_data_dir}) {
    fs::create_directories(d, ec);
    if (ec || !fs::is_directory(d)) throw InputError(d, 0, "cannot create folder: " + ec.message());
  }
  // Figures and their data from an earlier run must not pass for this run's: both
  // folders are reproduce's own, so their .png / .json / .npy / .log files go.
  for (const std::string& d : {out + "/figures", ctx.figures_data_dir})
    for (const auto& f : fs::directory_iterator(d, ec)) {
      const std::string ext = f.path().extension().string();
      if (f.is_regular_file(ec) && (ext == ".png" || ext == ".json" || ext == ".npy" || ext == ".log"))
        fs::remove(f.path(), ec);
    }

  // Cross-trial experiments evaluate F on one skeleton: the first trial's ASF.
  ctx.reference_asf = data.entry(0).asf;
  ctx.reference = &data.skeleton(ctx.reference_asf);

  long manifest_frames = 0;
  for (const ManifestEntry& e : data.manifest()) manifest_frames += e.frames;

  nlohmann::json results;
  results["seed"] = options.seed;
  results["quick"] = options.quick;
  results["exact"] = {{"enabled", options.exact}};
  results["threads"] = ctx.threads;
  results["paper"] = "Hauberg & Pedersen, Spatial measures between human poses for classification and "
                     "understanding, AMDO 2012";
  nlohmann::json timing;

  if (!options.quick) {
    ctx.say("loading " + std::to_string(data.size()) + " trials");
    const auto t = std::chrono::steady_clock::now();
    std::vector<int> all(data.size());
    for (int i = 0; i < data.size(); ++i) all[i] = i;
    data.load(all, ctx.threads);
    timing["load"] = experiments::seconds_since(t);
  }

  auto step = [&](const std::string& key, const std::string& title, auto&& fn) {
    ctx.say(title);
    const auto t = std::chrono::steady_clock::now();
    nlohmann::json r = fn();
    const double s = experiments::seconds_since(t);
    timing[key] = s;
    if (r.is_object() && r.contains("skipped")) ctx.say("  skipped: " + r["skipped"].get<std::string>());
    std::ostringstream line;
    line.precision(3);
    line << "  done in " << s << " s";
    ctx.say(line.str());
    return r;
  };

  results["ratio"] = step("ratio", "[1/7] ratio of geodesic to straight-line length (paper 3.1, fig. 3)",
                          [&] { return experiments::run_ratio(ctx); });
  if (results["ratio"].contains("geodesic_regularization")) {  // a top-level key of results.json
    results["geodesic_regularization"] = results["ratio"]["geodesic_regularization"];
    results["ratio"].erase("geodesic_regularization");
  }
  results["mds_two_persons"] = step("mds_two_persons", "[2/7] MDS of two persons' walks (paper 3.2, fig. 4a/b)",
                                    [&] { return experiments::run_mds_two_persons(ctx); });
  results["mds_first_component"] =
      step("mds_first_component", "[3/7] MDS first-component share of every trial (paper 3.2, fig. 4c)",
           [&] { return experiments::run_mds_first_component(ctx); });

  // Experiments 3 and 4 share their trials and distance matrices.
  auto walk_run = [&](const experiments::WalkRunSelection& sel, const std::string& suffix, const std::string& title,
                      double fps, const std::vector<Metric>& metrics) {
    nlohmann::json cls, clu;
    step("classification" + suffix, title, [&] {
      if (!sel.skipped.empty()) {
        cls = experiments::skipped(sel.skipped);
        clu = cls;
        return cls;
      }
      std::vector<int> rows = sel.walks, classes(sel.walks.size(), 0);
      rows.insert(rows.end(), sel.runs.begin(), sel.runs.end());
      classes.resize(rows.size(), 1);
      const experiments::FrameSet set = experiments::frame_set_at_fps(ctx, rows, classes, fps);
      std::ostringstream line;
      line << "  " << set.frames() << " frames of " << set.trials() << " trials at " << fps << " Hz; matrices for "
           << metrics.size() << " measures";
      ctx.say(line.str());
      const experiments::Matrices D = experiments::distance_matrices(ctx, set, metrics);
      cls = experiments::run_classification(ctx, set, D);
      cls["fps"] = fps;
      cls["skeleton"] = ctx.reference_asf;
      ctx.say("  clustering " + std::to_string(sel.walks.size() * sel.runs.size()) + " (walk, run) pairs");
      clu = experiments::run_clustering(ctx, set, D);
      ctx.say("  bandwidth scan, equal class sizes, gait phase, angle without extremities");
      clu.update(experiments::run_clustering_analyses(ctx, set, D, "clustering_scan" + suffix + ".json"));
      cls["source_frame_rates"] = clu["source_frame_rates"] = experiments::source_frame_rates(ctx, set);
      clu["fps"] = fps;
      clu["skeleton"] = ctx.reference_asf;
      if (!sel.subject.empty()) cls["subject"] = clu["subject"] = sel.subject;
      return cls;
    });
    return std::make_pair(cls, clu);
  };
  const std::vector<Metric> four{Metric::Angle, Metric::Position, Metric::Spheres, Metric::GeodesicApprox};
  const int k = options.quick ? 4 : 10;
  const experiments::WalkRunSelection main_sel = experiments::select_walk_run(data.manifest(), options.seed, k, k);
  {
    auto [cls, clu] =
        walk_run(main_sel, "", "[4/7] walk/run classification and clustering (paper 3.3, 3.4)", 12, four);
    results["classification"] = cls;
    results["clustering"] = clu;
  }
  {
    auto [cls, clu] =
        walk_run(experiments::select_one_person(data.manifest(), options.seed, options.quick ? 3 : 10, 2),
                 "_one_person", "[5/7] control: walks and runs of one person (not in the paper)", 12, four);
    results["classification_one_person"] = cls;
    results["clustering_one_person"] = clu;
  }
  // §3.3 over many draws of the trials, from one matrix per measure over every walk and run.
  if (results["classification"].is_object() && !results["classification"].contains("skipped"))
    results["classification"]["draws"] =
        step("classification_draws", "[5b] classification over 300 draws of the trials (paper 3.3, not in the paper)",
             [&] { return experiments::run_classification_draws(ctx, 300); });
  if (options.exact) {
    // All five measures on the same frames as [4/7], 12 Hz: about 172,000 exact
    // solves, about 5 ms each from the line between frames of different trials.
    // Each 16 x 16 tile of the matrix warm-starts its solves from neighbouring
    // pairs' curves (PairwiseOptions::geodesic_warm_start): half the steps.
    const double fps = options.quick ? 1 : 12;
    std::map<std::string, long> counts;
    double seconds = 0;
    ctx.geodesic_warm_start = true;
    ctx.geodesic_status_counts = &counts;
    ctx.geodesic_seconds = &seconds;
    auto [cls, clu] =
        walk_run(main_sel, "_exact", "[4b] the same trials with the exact geodesic (--exact)", fps, all_metrics());
    ctx.geodesic_warm_start = false;
    ctx.geodesic_status_counts = nullptr;
    ctx.geodesic_seconds = nullptr;
    results["classification_exact"] = cls;
    results["clustering_exact"] = clu;
    // The same frames as [4/7] (12 Hz in the full run): the exact geodesic's entries
    // belong beside the other measures' in classification and clustering too.
    const nlohmann::json& main_cls = results["classification"];
    if (!options.quick && cls.contains("geodesic") && main_cls.is_object() && !main_cls.contains("skipped") &&
        main_cls.value("frames", -1) == cls.value("frames", -2)) {
      results["classification"]["geodesic"] = cls["geodesic"];
      results["clustering"]["geodesic"] = clu["geodesic"];
      for (const char* key : {"bandwidth_scan", "equal_length", "phase_agreement"})
        if (clu.contains(key) && clu[key].contains("geodesic")) results["clustering"][key]["geodesic"] = clu[key]["geodesic"];
      if (clu.contains("analyses") && clu["analyses"]["measures"].contains("geodesic"))
        results["clustering"]["analyses"]["measures"]["geodesic"] = clu["analyses"]["measures"]["geodesic"];
    }
    results["exact"] = {
        {"enabled", true},
        {"frame_rate", fps},
        {"warm_start", true},
        {"seconds", seconds},  // the geodesic matrix alone
        {"status_counts", counts},
        {"method", "Each solve starts from a neighbouring pair's curve moved to its own ends "
                   "(PairwiseOptions::geodesic_warm_start): on the 588 frames of seed 2012 the values differ from "
                   "solves started on the straight line by median 3.4e-9, at most 2.5e-3 relative (E has several "
                   "local minima; docs/limits.md)"}};
  }

  results["mean_pose"] = step("mean_pose", "[6/7] mean pose of jumping jacks (paper fig. 1b)",
                              [&] { return experiments::run_mean_pose(ctx); });
  results["seed_sensitivity"] =
      step("seed_sensitivity", "[7/7] control: classification and clustering on other trial draws (not in the paper)",
           [&] { return experiments::run_seed_sensitivity(ctx, options.quick ? 2 : 10); });

  int loaded = 0;
  long loaded_frames = 0;
  for (int i = 0; i < data.size(); ++i)
    if (data.loaded(i)) ++loaded, loaded_frames += data.motion(i).frames();
  results["data"] = {{"dir", options.data_dir},
                     {"trials", data.size()},
                     {"frames", manifest_frames},
                     {"loaded_trials", loaded},
                     {"loaded_frames", loaded_frames},
                     {"reference_skeleton", ctx.reference_asf},
                     {"warnings", data.warnings()}};

  if (options.figures) {
    ctx.say("figures");
    const auto t = std::chrono::steady_clock::now();
    results["figures"] = experiments::make_figures(ctx, out);
    timing["figures"] = experiments::seconds_since(t);
    if (results["figures"]["status"] != "ok")
      ctx.say("  figures " + results["figures"]["status"].get<std::string>() + ": " +
              results["figures"].value("reason", std::string()));
  } else {
    results["figures"] = {{"status", "disabled"}, {"files", nlohmann::json::array()}};
  }
  results["viewer"] = experiments::write_viewer_page(ctx, results, out);
  results["timing"] = timing;
  results["seconds"] = experiments::seconds_since(start);

  write_file_atomic(out + "/report.md", experiments::format_report(results));
  std::string text = results.dump(2) + "\n";
  write_file_atomic(out + "/results.json", text);
  std::ostringstream line;
  line.precision(3);
  line << "wrote " << out << "/results.json and report.md in " << results["seconds"].get<double>() << " s";
  ctx.say(line.str());
  return text;
}

}  // namespace posegeo
