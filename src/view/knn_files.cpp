// Reading `posegeo knn` output (cli.md, knn) for the neighbours scene.
#include <bit>
#include <charconv>
#include <cstring>

#include "posegeo/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/text_file.hpp"
#include "view.hpp"

namespace posegeo::view {

namespace {

// The value of 'key': in a numpy header dict, up to the next ',' or '}' outside brackets.
std::string_view header_value(std::string_view dict, std::string_view key) {
  for (const char q : {'\'', '"'}) {
    const std::string k = std::string(1, q) + std::string(key) + std::string(1, q);
    std::size_t at = dict.find(k);
    if (at == std::string_view::npos) continue;
    std::size_t p = dict.find(':', at + k.size());
    if (p == std::string_view::npos) return {};
    ++p;
    while (p < dict.size() && dict[p] == ' ') ++p;
    int depth = 0;
    std::size_t e = p;
    for (; e < dict.size(); ++e) {
      const char c = dict[e];
      if (c == '(' || c == '[') ++depth;
      else if (c == ')' || c == ']') --depth;
      else if ((c == ',' || c == '}') && depth == 0) break;
    }
    return dict.substr(p, e - p);
  }
  return {};
}

}  // namespace

Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> read_npy_int64(const std::string& path) {
  static_assert(std::endian::native == std::endian::little, "read_npy_int64 assumes a little-endian host");
  const std::string data = read_file(path);
  auto fail = [&](const std::string& msg) { throw InputError(path, 0, msg); };
  if (data.size() < 10 || std::memcmp(data.data(), "\x93NUMPY", 6) != 0) fail("not a .npy file");
  const int major = static_cast<unsigned char>(data[6]);
  std::size_t hlen = 0, hstart = 10;
  if (major == 1) {
    hlen = static_cast<unsigned char>(data[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(data[9])) << 8);
  } else if (major == 2 || major == 3) {
    if (data.size() < 12) fail("truncated .npy header");
    for (int i = 0; i < 4; ++i) hlen |= static_cast<std::size_t>(static_cast<unsigned char>(data[8 + i])) << (8 * i);
    hstart = 12;
  } else {
    fail("unsupported .npy version " + std::to_string(major));
  }
  if (hlen > data.size() - hstart) fail("truncated .npy header");
  const std::string_view dict(data.data() + hstart, hlen);
  const std::string_view descr = header_value(dict, "descr");
  int width = 0;
  if (descr == "'<i8'" || descr == "\"<i8\"") width = 8;
  else if (descr == "'<i4'" || descr == "\"<i4\"") width = 4;
  else fail("expected an int64 ('<i8') array, not " + std::string(descr));
  if (header_value(dict, "fortran_order") != "False") fail("expected a C-order array (fortran_order False)");
  std::string_view shape = header_value(dict, "shape");
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')') fail("bad shape in .npy header");
  shape = shape.substr(1, shape.size() - 2);
  std::vector<long> dims;
  for (std::size_t p = 0; p < shape.size();) {
    while (p < shape.size() && (shape[p] == ' ' || shape[p] == ',')) ++p;
    if (p == shape.size()) break;
    long v = -1;
    auto [ptr, ec] = std::from_chars(shape.data() + p, shape.data() + shape.size(), v);
    if (ec != std::errc() || v < 0) fail("bad shape in .npy header");
    dims.push_back(v);
    p = static_cast<std::size_t>(ptr - shape.data());
  }
  if (dims.size() != 2) fail("expected a 2-D array (queries × k)");
  const std::size_t body = data.size() - hstart - hlen;
  if (dims[1] != 0 && static_cast<unsigned long>(dims[0]) > body / width / static_cast<unsigned long>(dims[1]))
    fail("truncated .npy data");
  if (static_cast<std::size_t>(dims[0] * dims[1]) * width != body) fail(".npy data size does not match its shape");
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(dims[0], dims[1]);
  const char* src = data.data() + hstart + hlen;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (width == 8) {
      std::int64_t v;
      std::memcpy(&v, src + 8 * i, 8);
      m.data()[i] = v;
    } else {
      std::int32_t v;
      std::memcpy(&v, src + 4 * i, 4);
      m.data()[i] = v;
    }
  }
  return m;
}

KnnFiles read_knn(const std::string& prefix) {
  KnnFiles k;
  k.indices = read_npy_int64(prefix + ".indices.npy");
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
