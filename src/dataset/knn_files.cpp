#include "posegeo/dataset/knn_files.hpp"

#include <filesystem>
#include <system_error>

#include "posegeo/core/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/text_file.hpp"

namespace posegeo {

KnnPaths knn_paths(const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (prefix.empty() || prefix.back() == '/' || fs::is_directory(prefix, ec))
    throw UsageError("--out '" + prefix + "': give a file prefix such as 'out/walks' (PREFIX.indices.npy, "
                     "PREFIX.distances.npy, PREFIX.rows.tsv), not " +
                     (prefix.empty() ? std::string("an empty one") : "a folder"));
  return {prefix + ".indices.npy", prefix + ".distances.npy", prefix + ".rows.tsv"};
}

std::vector<std::pair<std::string, std::string>> knn_file_contents(const std::string& prefix,
                                                                   const Eigen::Ref<const RowMatrixXi64>& indices,
                                                                   const Eigen::Ref<const RowMatrixXd>& distances,
                                                                   const std::vector<RowLabel>& rows) {
  const KnnPaths p = knn_paths(prefix);
  if (indices.rows() != distances.rows() || indices.cols() != distances.cols())
    throw UsageError("k-NN files: indices and distances differ in shape");
  return {{p.indices, npy_bytes(indices)}, {p.distances, npy_bytes(distances)}, {p.rows, rows_tsv(rows, p.rows)}};
}

void write_knn_files(const std::string& prefix, const Eigen::Ref<const RowMatrixXi64>& indices,
                     const Eigen::Ref<const RowMatrixXd>& distances, const std::vector<RowLabel>& rows) {
  write_files_atomic(knn_file_contents(prefix, indices, distances, rows));
}

KnnFiles read_knn_files(const std::string& prefix) {
  const KnnPaths p = knn_paths(prefix);
  KnnFiles k;
  k.indices = read_npy_int64(p.indices);
  k.distances = read_npy(p.distances);
  if (k.distances.rows() != k.indices.rows() || k.distances.cols() != k.indices.cols())
    throw InputError(p.distances, 0,
                     "shape " + std::to_string(k.distances.rows()) + "×" + std::to_string(k.distances.cols()) +
                         " does not match " + p.indices + " (" + std::to_string(k.indices.rows()) + "×" +
                         std::to_string(k.indices.cols()) + ")");
  k.rows = read_rows_tsv(p.rows);
  for (Eigen::Index i = 0; i < k.indices.size(); ++i) {
    const std::int64_t v = k.indices.data()[i];
    if (v < 0 || v >= static_cast<std::int64_t>(k.rows.size()))
      throw InputError(p.indices, 0,
                       "row number " + std::to_string(v) + " is not a row of " + p.rows + " (" +
                           std::to_string(k.rows.size()) + " rows)");
  }
  return k;
}

}  // namespace posegeo
