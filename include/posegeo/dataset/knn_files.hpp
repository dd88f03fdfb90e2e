#pragma once
// `posegeo knn`'s three files (docs/cli.md, knn): PREFIX.indices.npy (int64,
// queries × k), PREFIX.distances.npy (float64, the same shape) and
// PREFIX.rows.tsv (the database rows, rows_tsv.hpp). Written from plain arrays,
// read back checked against each other, for the CLI, Python and the viewer.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "posegeo/dataset/rows_tsv.hpp"
#include "posegeo/core/motion.hpp"

namespace posegeo {


struct KnnPaths {
  std::string indices, distances, rows;
};
// The three names of a prefix. A prefix that is empty, ends in '/' or names an
// existing folder is a UsageError (it would write hidden files `dir/.indices.npy`).
KnnPaths knn_paths(const std::string& prefix);

struct KnnFiles {
  RowMatrixXi64 indices;
  RowMatrixXd distances;
  std::vector<RowLabel> rows;  // the database rows
};

// The files' contents as (path, bytes), for publishing them together
// (write_files_atomic) with the rows' `file` relative to the prefix's folder.
std::vector<std::pair<std::string, std::string>> knn_file_contents(const std::string& prefix,
                                                                   const Eigen::Ref<const RowMatrixXi64>& indices,
                                                                   const Eigen::Ref<const RowMatrixXd>& distances,
                                                                   const std::vector<RowLabel>& rows);
// Writes them, all or none.
void write_knn_files(const std::string& prefix, const Eigen::Ref<const RowMatrixXi64>& indices,
                     const Eigen::Ref<const RowMatrixXd>& distances, const std::vector<RowLabel>& rows);
// Reads them: shapes must agree and every index must be a row of the rows file
// (InputError naming the file otherwise).
KnnFiles read_knn_files(const std::string& prefix);

}  // namespace posegeo
