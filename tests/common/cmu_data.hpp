#pragma once
// The CMU data for tests: found like the library finds it, and a loud failure
// (never a skip) when it is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "posegeo/dataset/data_path.hpp"

namespace posegeo::test {

inline std::string cmu_dir() {
  try {
    return find_data_dir();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the CMU data is missing (" << e.what()
                  << "); set POSEGEO_DATA or put it at ../shared/data/cmu";
    throw;
  }
}

inline std::string cmu(const std::string& relative) { return cmu_dir() + "/" + relative; }

}  // namespace posegeo::test
