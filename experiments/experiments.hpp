#pragma once
// The experiments of Hauberg & Pedersen (AMDO 2012) as `reproduce` runs them. Each
// returns its part of results.json ({"skipped": reason} where the data cannot
// support it) and writes what its figures need into ctx.figures_data_dir.
#include <nlohmann/json.hpp>
#include <string>

#include "context.hpp"
#include "frame_set.hpp"
#include "trial_selection.hpp"

namespace posegeo::experiments {

// §3.1, fig. 3: L(geodesic) / L(straight line) for random pairs of one walking trial.
nlohmann::json run_ratio(Context& ctx);

// §3.2, fig. 4a/b: classical MDS of the walks of two persons under angle and geodesic-approx.
nlohmann::json run_mds_two_persons(Context& ctx);
// §3.2, fig. 4c: share of the first MDS component in every trial, both measures.
nlohmann::json run_mds_first_component(Context& ctx);

// §3.3: leave-one-trial-out nearest-neighbour walk/run classification. `set` holds
// the trials (class 0 = walk, 1 = run), `D` one matrix per measure over its frames.
nlohmann::json run_classification(const Context& ctx, const FrameSet& set, const Matrices& D);
// §3.3 over `draws` random draws of the trials per stratum (classification_draws.cpp):
// results.json's classification.draws.
nlohmann::json run_classification_draws(Context& ctx, int draws);
// §3.4: medoid-shift with two clusters on every (walk, run) pair of trials of `set`.
nlohmann::json run_clustering(const Context& ctx, const FrameSet& set, const Matrices& D);
// §3.4 measured further (clustering_scan.cpp), on whatever measures D holds: the
// accuracy over the whole range of bandwidths giving two clusters, tasks of equal
// class sizes, angle without the extremity dofs, agreement with the gait phase.
// Keys to merge into run_clustering's object.
nlohmann::json run_clustering_analyses(const Context& ctx, const FrameSet& set, const Matrices& D,
                                       const std::string& figure_name);

// Beyond the paper: experiments 3 and 4 (angle, position, spheres, geodesic-approx)
// on the trial selections of seeds S+1 … S+seeds; spread of the accuracies.
nlohmann::json run_seed_sensitivity(Context& ctx, int seeds);

// Fig. 1b: Euclidean mean of joint positions vs the intrinsic mean of a jumping-jacks trial.
nlohmann::json run_mean_pose(Context& ctx);

// OUT/viewer.html: the §3.1 pairs and §3.2 embeddings in the browser viewer (issue 14);
// {"page": "viewer.html", "scenes": [...]} or {"skipped": reason}.
nlohmann::json write_viewer_page(Context& ctx, const nlohmann::json& results, const std::string& out_dir);

// report.md from the results.
std::string format_report(const nlohmann::json& results);

// Runs experiments/figures.py on OUT (reads OUT/figures-data, writes OUT/figures).
nlohmann::json make_figures(const Context& ctx, const std::string& out_dir);

// Writes a JSON value into ctx.figures_data_dir/name.
void write_figure_data(const Context& ctx, const std::string& name, const nlohmann::json& value);

}  // namespace posegeo::experiments
