#pragma once
// `posegeo reproduce`: every experiment of Hauberg & Pedersen (AMDO 2012) on a data
// folder laid out like ../shared/data/cmu. Writes OUT/results.json, OUT/report.md
// and OUT/figures/*.png.
#include <functional>
#include <string>

namespace posegeo {

struct ReproduceOptions {
  std::string data_dir;             // holds manifest.tsv (already resolved by the caller)
  std::string out_dir = "results";
  unsigned seed = 2012;             // picks the trials and pairs; listed in results.json
  bool quick = false;               // fewer pairs and trials, same code paths
  bool exact = false;               // also the exact geodesic in experiments 3 and 4
  int threads = 0;                  // 0 = all cores
  bool figures = true;              // run the matplotlib script for figures/*.png
  // One line per experiment and progress within it, for stderr.
  std::function<void(const std::string&)> progress;
};

// Runs everything and returns the text it wrote to results.json (a JSON object; the
// header stays free of a JSON library, parse it with the one you use). Throws InputError for
// unreadable data and UsageError for bad options; an experiment that the data cannot
// support is skipped with its reason in the results, not an error.
std::string reproduce(const ReproduceOptions& options);

}  // namespace posegeo
