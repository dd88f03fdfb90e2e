#pragma once
// Where the CMU data lives: --data, $POSEGEO_DATA, ./data/cmu, ../shared/data/cmu.
#include <optional>
#include <string>
#include <vector>

namespace posegeo {

// The first of: `explicit_dir` (when given; it must exist), $POSEGEO_DATA,
// ./data/cmu, ../shared/data/cmu that holds a manifest.tsv. Throws InputError
// listing what was tried when none does.
std::string find_data_dir(const std::optional<std::string>& explicit_dir = std::nullopt);

struct ManifestEntry {
  std::string trial, subject, file, asf, label, description;
  long frames = 0;
  double fps = 120.0;
};

// Reads manifest.tsv (header line names the columns). Paths stay relative to `dir`.
std::vector<ManifestEntry> read_manifest(const std::string& dir);

}  // namespace posegeo
