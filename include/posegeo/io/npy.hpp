#pragma once
// NumPy .npy files (format 1.0, float64 or int64 little-endian, C order).
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "posegeo/io/output_files.hpp"

namespace posegeo {

// Writes whole or not at all (temporary file, then rename). Throws InputError on I/O failure.
void write_npy(const std::string& path, const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
// int64 ('<i8'), e.g. neighbour indices.
void write_npy(const std::string& path,
               const Eigen::Ref<const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
// Streams a .npy into output i of `out` (output_files.hpp): header, then the rows
// straight from the matrix, so a large matrix is never held twice in memory.
void write_npy(OutputFiles& out, std::size_t i,
               const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
void write_npy(OutputFiles& out, std::size_t i,
               const Eigen::Ref<const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
// The bytes of those files, for publishing several files together (write_files_atomic).
std::string npy_bytes(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
std::string npy_bytes(
    const Eigen::Ref<const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& m);
// The header of such a file with rows × cols float64 (int64: '<i8') values, a
// multiple of 64 bytes: the values follow it, row after row, for writers that put
// them in place themselves (the MPI driver writes each rank's rows at their offsets).
std::string npy_header(std::int64_t rows, std::int64_t cols, bool int64 = false);
// 1-D or 2-D arrays (1-D as n × 1), C or Fortran order; InputError naming the file otherwise.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> read_npy(const std::string& path);
// The same for int64 ('<i8') or int32 ('<i4') arrays, e.g. knn's indices.
Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> read_npy_int64(const std::string& path);

}  // namespace posegeo
