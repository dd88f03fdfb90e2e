#pragma once
// The CMU data folder for the benchmarks, found as the command line finds it
// ($POSEGEO_DATA, ./data/cmu, ../shared/data/cmu; posegeo::find_data_dir). Without
// it a benchmark says so and exits with status 3 instead of aborting on an exception.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "posegeo/dataset/data_path.hpp"

namespace posegeo::bench {

inline const std::string& data_dir() {
  static const std::string dir = [] {
    try {
      return find_data_dir();
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "posegeo benchmark: %s\n"
                   "  (run it from the repository root, or set POSEGEO_DATA to a folder laid out like "
                   "../shared/data/cmu)\n",
                   e.what());
      std::fflush(stderr);
      std::exit(3);
    }
  }();
  return dir;
}

}  // namespace posegeo::bench
