#pragma once
// NumPy .npy files (format 1.0, float64 little-endian, C order).
#include <Eigen/Core>
#include <string>

namespace posegeo {

// Writes whole or not at all (temporary file, then rename). Throws InputError on I/O failure.
void write_npy(const std::string& path, const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> read_npy(const std::string& path);

}  // namespace posegeo
