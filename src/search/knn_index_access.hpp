#pragma once
// The MPI driver's seam into k-NN (src/mpi; private: posegeo_internal): rows
// first … first + count − 1 of a k-NN graph, the same bits as those rows of
// KnnIndex::graph(options), for splitting one graph over processes.
#include "posegeo/search/knn.hpp"

namespace posegeo::detail {

struct KnnIndexAccess {
  static KnnResult graph_rows(const KnnIndex& index, const KnnOptions& options, Eigen::Index first,
                              Eigen::Index count) {
    return index.graph(options, first, count);
  }
};

}  // namespace posegeo::detail
