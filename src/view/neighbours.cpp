// The neighbours scene's queries from `posegeo knn`'s files (view.hpp).
#include <filesystem>

#include "posegeo/core/error.hpp"
#include "view/view.hpp"

namespace posegeo::view {

std::vector<NeighbourQuery> neighbour_queries(const KnnFiles& k, MotionLoader& loader, const std::vector<long>& show,
                                              const RowMatrixXd& query_thetas,
                                              const std::vector<std::string>& query_labels) {
  const long q = static_cast<long>(k.indices.rows());
  const bool given = query_thetas.rows() > 0;
  if (given && query_thetas.rows() != q)
    throw UsageError("view neighbours: " + std::to_string(query_thetas.rows()) + " query poses given, but the knn files have " +
                     std::to_string(q) + " queries");
  if (!given && q > static_cast<long>(k.rows.size()))
    throw UsageError("view neighbours: the knn files have " + std::to_string(q) + " queries but " +
                     std::to_string(k.rows.size()) + " database rows: give the queries' poses");
  auto pose_of = [&](const RowLabel& r) { return loader.pose(r.file + "@" + std::to_string(r.index)); };
  auto base = [](const std::string& path) { return std::filesystem::path(path).filename().string(); };
  std::vector<NeighbourQuery> out;
  for (long qi : show) {
    if (qi < 0 || qi >= q) throw UsageError("view neighbours: no query " + std::to_string(qi));
    NeighbourQuery nq;
    if (given) {
      nq.label = static_cast<std::size_t>(qi) < query_labels.size() ? query_labels[static_cast<std::size_t>(qi)]
                                                                     : "query " + std::to_string(qi);
      nq.theta = query_thetas.row(qi).transpose();
    } else {
      const RowLabel& r = k.rows[static_cast<std::size_t>(qi)];
      nq.label = "row " + std::to_string(qi) + ": " + base(r.file) + " @ " + std::to_string(r.index);
      nq.theta = pose_of(r);
    }
    for (long j = 0; j < k.indices.cols(); ++j) {
      const long row = static_cast<long>(k.indices(qi, j));
      const RowLabel& r = k.rows[static_cast<std::size_t>(row)];
      nq.neighbours.push_back({row, r.file, r.index, k.distances(qi, j), pose_of(r)});
    }
    out.push_back(std::move(nq));
  }
  return out;
}

}  // namespace posegeo::view
