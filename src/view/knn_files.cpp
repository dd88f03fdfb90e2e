// Reading `posegeo knn` output (cli.md, knn) for the neighbours scene.
#include <bit>
#include <charconv>
#include <cstring>

#include "posegeo/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/text_file.hpp"
#include "view.hpp"

namespace posegeo::view {

KnnFiles read_knn(const std::string& prefix) {
  KnnFiles k;
  k.indices = posegeo::read_npy_int64(prefix + ".indices.npy");
  const std::string dpath = prefix + ".distances.npy";
  k.distances = read_npy(dpath);
  if (k.distances.rows() != k.indices.rows() || k.distances.cols() != k.indices.cols())
    throw InputError(dpath, 0, "shape " + std::to_string(k.distances.rows()) + "×" + std::to_string(k.distances.cols()) +
                                   " does not match " + prefix + ".indices.npy (" + std::to_string(k.indices.rows()) +
                                   "×" + std::to_string(k.indices.cols()) + ")");
  const std::string rpath = prefix + ".rows.tsv";
  const std::string text = read_file(rpath);
  long line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    if (line == 1) {
      if (row.rfind("row\t", 0) != 0) throw InputError(rpath, line, "expected the header 'row<TAB>file<TAB>index'");
      continue;
    }
    if (row.empty()) continue;
    const std::size_t t1 = row.find('\t'), t2 = row.rfind('\t');
    if (t1 == std::string::npos || t2 == t1) throw InputError(rpath, line, "expected 'row<TAB>file<TAB>index'");
    long r = -1, idx = -1;
    auto [p1, e1] = std::from_chars(row.data(), row.data() + t1, r);
    auto [p2, e2] = std::from_chars(row.data() + t2 + 1, row.data() + row.size(), idx);
    if (e1 != std::errc() || p1 != row.data() + t1 || e2 != std::errc() || p2 != row.data() + row.size() || idx < 0)
      throw InputError(rpath, line, "expected 'row<TAB>file<TAB>index' with whole numbers");
    if (r != static_cast<long>(k.rows.size()))
      throw InputError(rpath, line, "row " + std::to_string(r) + " out of order (expected " + std::to_string(k.rows.size()) + ")");
    k.rows.push_back({row.substr(t1 + 1, t2 - t1 - 1), idx});
  }
  for (Eigen::Index i = 0; i < k.indices.size(); ++i) {
    const std::int64_t v = k.indices.data()[i];
    if (v < 0 || v >= static_cast<std::int64_t>(k.rows.size()))
      throw InputError(prefix + ".indices.npy", 0,
                       "row number " + std::to_string(v) + " is not a row of " + rpath + " (" +
                           std::to_string(k.rows.size()) + " rows)");
  }
  return k;
}

}  // namespace posegeo::view
