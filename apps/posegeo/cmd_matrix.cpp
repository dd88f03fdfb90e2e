// posegeo matrix: the distance matrix over the selected frames of many motions.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>

#include "cluster.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "measure_args.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/output_files.hpp"
#include "posegeo/core/limits.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/measures/pairwise.hpp"
#include "posegeo/dataset/pose_set.hpp"
#include "posegeo/dataset/rows_tsv.hpp"
#include "progress.hpp"

namespace posegeo::cli {

namespace {

struct MatrixArgs {
  LoadArgs load;
  FrameArgs frames;
  MeasureArgs measure;
  std::string out, labels;
  std::vector<std::string> motions;
  int threads = 0;
  bool json = false;
};

// The output of one metric: OUT itself for a single metric, else OUT with the
// metric's name before ".npy" (D.npy -> D.angle.npy).
std::string out_path(const std::string& out, Metric m, bool several) {
  if (!several) return out;
  return out.substr(0, out.size() - 4) + "." + std::string(metric_name(m)) + ".npy";
}

void run_matrix(const MatrixArgs& args) {
  const std::vector<Metric> metrics = metric_list(args.measure);
  std::vector<MeasureSpec> specs;  // every option checked before any work
  for (Metric m : metrics) specs.push_back(measure_spec(args.measure, m));
  const bool several = metrics.size() > 1;
  if (args.out.size() < 4 || args.out.compare(args.out.size() - 4, 4, ".npy") != 0)
    throw UsageError("--out " + args.out + ": expected a .npy path");
  std::vector<std::string> paths;
  for (Metric m : metrics) paths.push_back(out_path(args.out, m, several));
  if (!args.labels.empty()) {
    paths.push_back(args.labels);
    for (const std::string& m : args.motions) check_tsv_field(m, "file name");  // before any work
  }
  check_outputs(paths, args.motions, args.load);
  // Under mpirun the matrices go through MPI-IO into a temporary that rank 0 renames:
  // a regular file only (a symlink's target, as OutputFiles writes it), never a device.
  std::vector<std::string> job_paths;
  if (in_job())
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      const OutputTarget t = resolve_output(paths[k]);
      if (t.write_through)
        throw UsageError("--out " + paths[k] +
                         ": under mpirun a matrix is written with MPI-IO into a regular file, not a device or FIFO");
      job_paths.push_back(t.final_path);
    }
  const FrameSelection selection = frame_selection(args.frames);
  const int threads = resolve_threads(args.threads);

  MotionLoader loader = make_loader(args.load);
  const PoseSet set = load_pose_set(loader, args.motions, selection, threads);
  const Skeleton& s = *set.model;
  const std::size_t n = set.rows.size();
  if (n == 0) {
    for (const std::string& f : args.motions)
      if (loader.motion(f).frames() > 0)
        throw UsageError("no frames selected: --frames, --fps or --stride leave none of the motions' frames");
    throw InputError(args.motions.front(), 0,
                     "holds no frames" + std::string(args.motions.size() > 1 ? " (nor do the other motions)" : "") +
                         ": a matrix needs at least one");
  }
  const std::size_t pairs = n * (n - 1) / 2;
  // One process: one n x n matrix in memory at a time (several metrics reuse it),
  // streamed to its file. (Under mpirun each rank holds only its blocks.)
  if (!in_job())
    check_memory(8.0 * static_cast<double>(n) * static_cast<double>(n),
                 "the " + std::to_string(n) + " x " + std::to_string(n) + " matrix", "");

  Json outs = Json::object();
  double seconds = 0;
  OutputFiles files;  // every output of this process published together, once all are complete
  Eigen::MatrixXd D;  // the one n x n buffer (single process)
  std::map<std::string, long> status_counts;  // the exact geodesic's solves, by status (one process)
  std::vector<std::string> inputs = args.motions;
  inputs.insert(inputs.begin(), s.source);
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    const Metric metric = metrics[k];
    Progress progress("matrix " + std::string(metric_name(metric)), pairs);
    PairwiseOptions o;
    static_cast<MeasureSpec&>(o) = specs[k];
    if (metric == Metric::Geodesic && !in_job()) o.geodesic_status_counts = &status_counts;
    o.threads = threads;
    o.progress = [&](std::size_t done, std::size_t) { progress.update(done); };
    if (in_job()) {  // under mpirun: every rank its blocks, one .npy written with MPI-IO (cluster.hpp)
      seconds += job_pairwise_npy(s, set.theta, o, job_paths[k]);
      progress.finish();
    } else {
      if (D.size() == 0) D.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
      auto t0 = std::chrono::steady_clock::now();
      pairwise_distances_into(s, set.theta, D, o);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress.finish();
      require_finite(D, "the " + std::string(metric_name(metric)) + " matrix", inputs);
      // D is symmetric, so its column-major storage is also its C-order layout.
      write_npy(files, files.open(paths[k]), Eigen::Map<const RowMatrixXd>(D.data(), D.rows(), D.cols()));
    }
    outs[std::string(metric_name(metric))] = paths[k];
  }
  if (!args.labels.empty() && writes_outputs()) files.write(files.open(args.labels), rows_tsv(set, args.labels));
  files.publish();

  Json out = {{"n", n},
              {"metric", several ? args.measure.metric : std::string(metric_name(metrics.front()))},
              {"segments", args.measure.segments},
              {"pairs", pairs},
              {"seconds", seconds},
              {"pairs_per_second", seconds > 0 ? static_cast<double>(pairs * metrics.size()) / seconds : 0.0},
              {"threads", threads},
              {"ranks", ranks()},
              {"out", several ? Json(outs) : Json(args.out)}};
  if (!args.labels.empty()) out["labels"] = args.labels;
  if (std::find(metrics.begin(), metrics.end(), Metric::Geodesic) != metrics.end()) {
    out["regularization"] = args.measure.regularization;
    if (!in_job()) out["geodesic_status_counts"] = status_counts;
  }
  if (args.json) {
    print_json(out);
    return;
  }
  for (auto& [name, path] : outs.items())
    std::cout << "wrote " << n << "x" << n << " " << name << " matrix to " << path.get<std::string>() << '\n';
  std::cout << "(" << pairs << " pairs per matrix in " << seconds << " s, " << out["pairs_per_second"].get<double>()
            << " pairs/s, " << threads << " threads)\n";
}

}  // namespace

void add_matrix(CLI::App& app) {
  auto a = std::make_shared<MatrixArgs>();
  auto* cmd = app.add_subcommand("matrix", "Distance matrix over the frames of motions (.npy)");
  add_load_options(cmd, a->load);
  cmd->add_option("motions", a->motions, "Motion files (.amc, .amc.gz, .bvh)")->required();
  add_measure_options(cmd, a->measure, Metrics::List);
  add_frame_options(cmd, a->frames);
  cmd->add_option("--out", a->out, "Output matrix, float64 .npy (several metrics: OUT.<metric>.npy)")->required();
  cmd->add_option("--labels", a->labels, "Also write row, file, index, time, trial of every row (.tsv)");
  add_threads_option(cmd, a->threads);
  add_json_option(cmd, a->json);
  cmd->callback([a] { as_job([&] { run_matrix(*a); }); });
}

}  // namespace posegeo::cli
