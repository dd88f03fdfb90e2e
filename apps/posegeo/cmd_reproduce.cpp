// posegeo reproduce: the paper's experiments, results.json, report.md and figures.
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/dataset/data_path.hpp"
#include "posegeo/experiments/reproduce.hpp"

namespace posegeo::cli {

namespace {

struct ReproduceArgs {
  std::string data, out = "results";
  unsigned seed = 2012;
  int threads = 0;
  bool quick = false, exact = false, no_figures = false, json = false;
};

void run_reproduce(const ReproduceArgs& a) {
  ReproduceOptions o;
  o.data_dir = find_data_dir(a.data.empty() ? std::nullopt : std::optional<std::string>(a.data));
  o.out_dir = a.out;
  o.seed = a.seed;
  o.quick = a.quick;
  o.exact = a.exact;
  o.threads = resolve_threads(a.threads);
  o.figures = !a.no_figures;
  o.progress = [](const std::string& line) {
    std::cerr << "reproduce: " << line << '\n';
    std::cerr.flush();
  };
  o.progress("data " + o.data_dir + ", out " + o.out_dir + (o.quick ? " (quick)" : ""));
  const nlohmann::json results = nlohmann::json::parse(reproduce(o));
  if (a.json) {
    std::cout << results.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    return;
  }
  std::cout << "wrote " << o.out_dir << "/results.json, " << o.out_dir << "/report.md and " << o.out_dir
            << "/figures/ in " << results.value("seconds", 0.0) << " s\n";
}

}  // namespace

void add_reproduce(CLI::App& app) {
  auto a = std::make_shared<ReproduceArgs>();
  auto* cmd = app.add_subcommand("reproduce", "Run the paper's experiments and write a report");
  cmd->add_option("--data", a->data,
                  "Data folder with manifest.tsv (default: $POSEGEO_DATA, ./data/cmu, ../shared/data/cmu)");
  cmd->add_option("--out", a->out, "Output folder (default results/)");
  cmd->add_option("--seed", a->seed, "Seed of the trial and pair choices (default 2012)");
  cmd->add_flag("--quick", a->quick, "Fewer pairs and trials, same code paths");
  cmd->add_flag("--exact", a->exact, "Also the exact geodesic in classification and clustering (slow)");
  cmd->add_flag("--no-figures", a->no_figures, "Skip the matplotlib figures");
  add_threads_option(cmd, a->threads);
  add_json_option(cmd, a->json, "results.json");
  cmd->callback([a] { run_reproduce(*a); });
}

}  // namespace posegeo::cli
