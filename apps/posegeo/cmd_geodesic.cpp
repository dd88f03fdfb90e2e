// posegeo geodesic: the shortest motion between two poses, written as AMC or BVH.
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "measure_args.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/core/pose_ref.hpp"

namespace posegeo::cli {

namespace {

struct GeodesicArgs {
  LoadArgs load;
  MeasureArgs measure;
  std::string a, b, out;
  bool line = false, json = false;
};

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

void run_geodesic(const GeodesicArgs& args) {
  const bool bvh = ends_with(args.out, ".bvh");
  if (!bvh && !ends_with(args.out, ".amc") && !ends_with(args.out, ".amc.gz"))
    throw UsageError("--out " + args.out + ": expected a .amc, .amc.gz or .bvh path");
  const MeasureSpec spec = geodesic_spec(args.measure);
  check_outputs({args.out}, {args.a, args.b}, args.load);
  MotionLoader loader = make_loader(args.load);
  const Skeleton& s = loader.model(parse_pose_ref(args.a).file);
  if (!bvh && s.format == ModelFormat::Bvh)
    throw UsageError("--out " + args.out + ": an AMC needs an ASF model; " + s.source +
                     " is a BVH model (write .bvh)");
  const Eigen::VectorXd a = loader.pose(args.a), b = loader.pose(args.b);

  Geodesic g = geodesic(s, a, b, geodesic_options(spec));
  const std::vector<std::string> inputs = {s.source, args.a, args.b};
  require_finite(g.summary.length, "the geodesic's length", inputs);
  require_finite(g.summary.line_length, "the straight line's length", inputs);
  require_finite(g.curve, "the geodesic", inputs);

  // A playable motion: the curve's poses with the root at the origin, unrotated.
  Motion m;
  m.source = args.out;
  m.fps = loader.frame(args.a).first->fps;
  m.theta = args.line ? straight_line(a, b, spec.segments) : g.curve;
  m.root = RowMatrixXd::Zero(m.theta.rows(), 6);
  for (int i = 0; i < m.theta.rows(); ++i) m.frame_numbers.push_back(i + 1);
  if (bvh)
    write_bvh(args.out, make_bvh(m, s));
  else
    write_amc(args.out, m, s);

  Json out = summary_json(g.summary);
  out["segments"] = spec.segments;
  out["regularization"] = spec.geodesic.regularization;
  out["curve"] = args.line ? "line" : "geodesic";
  out["out"] = args.out;
  if (args.json) {
    print_json(out);
    return;
  }
  std::cout << "geodesic length " << g.summary.length << " (line " << g.summary.line_length << ", ratio "
            << g.summary.ratio << ", " << g.summary.iterations << " iterations, " << geodesic_status_name(g.summary.status)
            << ")\nwrote " << m.theta.rows() << " frames of the " << (args.line ? "straight line" : "geodesic")
            << " to " << args.out << '\n';
}

}  // namespace

void add_geodesic(CLI::App& app) {
  auto a = std::make_shared<GeodesicArgs>();
  auto* cmd = app.add_subcommand("geodesic", "The geodesic between two poses, written as a motion");
  add_load_options(cmd, a->load, "Reference model, .asf or .bvh (default: POSE_A's own)");
  cmd->add_option("pose_a", a->a, "First pose, FILE@INDEX (0-based)")->required();
  cmd->add_option("pose_b", a->b, "Second pose, FILE@INDEX")->required();
  add_measure_options(cmd, a->measure, Metrics::None);
  cmd->add_option("--out", a->out, "Output motion: .amc, .amc.gz or .bvh")->required();
  cmd->add_flag("--line", a->line, "Write the straight line in angle space instead");
  add_json_option(cmd, a->json);
  cmd->callback([a] { run_geodesic(*a); });
}

}  // namespace posegeo::cli
