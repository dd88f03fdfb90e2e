#include "posegeo/io/npy.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

#include "posegeo/core/error.hpp"
#include "text_scan.hpp"
#include "posegeo/io/output_files.hpp"
#include "posegeo/io/text_file.hpp"

namespace posegeo {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The value of `'key':` in a numpy header dict, up to the next ',' at depth 0.
std::string_view dict_value(std::string_view dict, std::string_view key) {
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
      char c = dict[e];
      if (c == '(' || c == '[') ++depth;
      else if (c == ')' || c == ']') --depth;
      else if ((c == ',' || c == '}') && depth == 0) break;
    }
    return dict.substr(p, e - p);
  }
  return {};
}

}  // namespace

namespace {

// The header of a C-order .npy of 8-byte elements (descr '<f8', '<i8'): magic (6),
// version (2), length (2), the dict, '\n', padded to a multiple of 64.
std::string header_of(std::int64_t rows, std::int64_t cols, const char* descr) {
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  const std::size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
  header.append(total - 10 - header.size() - 1, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  return out + header;
}

// Little-endian host (x86-64, aarch64): the values go out as they are.
static_assert(std::endian::native == std::endian::little, "write_npy assumes a little-endian host");

// Streams the file into output i of `out`: the header, then the rows straight
// from the matrix (no second copy of a large matrix in memory).
template <class M>
void stream_npy(OutputFiles& out, std::size_t i, const M& m, const char* descr) {
  using T = typename M::Scalar;
  static_assert(sizeof(T) == 8);
  out.write(i, header_of(m.rows(), m.cols(), descr));
  if (m.size() == 0) return;
  if (m.outerStride() == m.cols()) {  // contiguous rows: one write
    out.write(i, m.data(), static_cast<std::size_t>(m.size()) * sizeof(T));
    return;
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r)  // a Ref may have an outer stride
    out.write(i, m.row(r).data(), static_cast<std::size_t>(m.cols()) * sizeof(T));
}

template <class M>
std::string npy_of(const M& m, const char* descr) {
  using T = typename M::Scalar;
  std::string out = header_of(m.rows(), m.cols(), descr);
  const std::size_t at = out.size();
  out.resize(at + static_cast<std::size_t>(m.size()) * sizeof(T));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    if (m.cols() > 0)
      std::memcpy(out.data() + at + static_cast<std::size_t>(r * m.cols()) * sizeof(T), m.row(r).data(),
                  static_cast<std::size_t>(m.cols()) * sizeof(T));
  return out;
}

using MatrixI64 = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

std::string npy_header(std::int64_t rows, std::int64_t cols, bool int64) {
  return header_of(rows, cols, int64 ? "<i8" : "<f8");
}
std::string npy_bytes(const Eigen::Ref<const Matrix>& m) { return npy_of(m, "<f8"); }
std::string npy_bytes(const Eigen::Ref<const MatrixI64>& m) { return npy_of(m, "<i8"); }

void write_npy(OutputFiles& out, std::size_t i, const Eigen::Ref<const Matrix>& m) { stream_npy(out, i, m, "<f8"); }
void write_npy(OutputFiles& out, std::size_t i, const Eigen::Ref<const MatrixI64>& m) {
  stream_npy(out, i, m, "<i8");
}

void write_npy(const std::string& path, const Eigen::Ref<const Matrix>& m) {
  OutputFiles out;
  write_npy(out, out.open(path), m);
  out.publish();
}
void write_npy(const std::string& path, const Eigen::Ref<const MatrixI64>& m) {
  OutputFiles out;
  write_npy(out, out.open(path), m);
  out.publish();
}

namespace {

// A parsed .npy file: its dtype, order, 2-D shape (1-D as n × 1) and data bytes.
struct NpyFile {
  std::string data;
  std::string_view descr;
  bool fortran = false;
  long rows = 0, cols = 0;
  const char* body = nullptr;
  std::size_t body_size = 0;
};

// `widths(descr)` gives the item size of an accepted dtype, 0 for others.
template <class Widths>
NpyFile parse_npy(const std::string& path, const char* wanted, Widths widths) {
  NpyFile f;
  f.data = read_file(path);
  const std::string& data = f.data;
  auto fail = [&](const std::string& msg) { throw InputError(path, 0, msg); };
  if (data.size() < 10 || std::memcmp(data.data(), "\x93NUMPY", 6) != 0) fail("not a .npy file");
  const int major = static_cast<unsigned char>(data[6]);
  std::size_t hlen = 0, hstart = 0;
  if (major == 1) {
    hlen = static_cast<unsigned char>(data[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(data[9])) << 8);
    hstart = 10;
  } else if (major == 2 || major == 3) {
    if (data.size() < 12) fail("truncated .npy header");
    for (int i = 0; i < 4; ++i) hlen |= static_cast<std::size_t>(static_cast<unsigned char>(data[8 + i])) << (8 * i);
    hstart = 12;
  } else {
    fail("unsupported .npy version " + std::to_string(major));
  }
  if (hlen > data.size() - hstart) fail("truncated .npy header");
  const std::string_view dict(data.data() + hstart, hlen);
  f.descr = dict_value(dict, "descr");
  const std::size_t width = widths(f.descr);
  if (width == 0) fail(std::string("only ") + wanted + " .npy files are read, not " + scan::quote(f.descr));
  const std::string_view fortran = dict_value(dict, "fortran_order");
  if (fortran != "False" && fortran != "True") fail("bad fortran_order in .npy header");
  f.fortran = fortran == "True";
  std::string_view shape = dict_value(dict, "shape");
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')') fail("bad shape in .npy header");
  shape = shape.substr(1, shape.size() - 2);
  std::vector<long> dims;
  std::size_t p = 0;
  while (p < shape.size()) {
    while (p < shape.size() && (shape[p] == ' ' || shape[p] == ',')) ++p;
    if (p == shape.size()) break;
    long v = -1;
    auto [ptr, ec] = std::from_chars(shape.data() + p, shape.data() + shape.size(), v);
    if (ec != std::errc() || v < 0) fail("bad shape in .npy header");
    dims.push_back(v);
    p = static_cast<std::size_t>(ptr - shape.data());
  }
  if (dims.size() > 2) fail("only 1-D and 2-D .npy arrays are read");
  f.rows = dims.empty() ? 1 : dims[0];
  f.cols = dims.size() == 2 ? dims[1] : 1;
  f.body_size = data.size() - hstart - hlen;
  if (f.cols != 0 && static_cast<unsigned long>(f.rows) > f.body_size / width / static_cast<unsigned long>(f.cols))
    fail("truncated .npy data");
  if (static_cast<std::size_t>(f.rows) * static_cast<std::size_t>(f.cols) * width != f.body_size)
    fail(".npy data size does not match its shape");
  f.body = data.data() + hstart + hlen;
  return f;
}

// Element e of the file in C order, whatever its storage order.
std::size_t c_order_index(const NpyFile& f, Eigen::Index e) {
  if (!f.fortran || f.cols == 0) return static_cast<std::size_t>(e);
  const Eigen::Index r = e / f.cols, c = e % f.cols;
  return static_cast<std::size_t>(c * f.rows + r);
}

}  // namespace

Matrix read_npy(const std::string& path) {
  const NpyFile f = parse_npy(path, "float64 ('<f8')", [](std::string_view d) -> std::size_t {
    return d == "'<f8'" || d == "\"<f8\"" ? 8 : 0;
  });
  Matrix m(f.rows, f.cols);
  for (Eigen::Index e = 0; e < m.size(); ++e) std::memcpy(m.data() + e, f.body + 8 * c_order_index(f, e), 8);
  return m;
}

MatrixI64 read_npy_int64(const std::string& path) {
  const NpyFile f = parse_npy(path, "int64 ('<i8') or int32 ('<i4')", [](std::string_view d) -> std::size_t {
    if (d == "'<i8'" || d == "\"<i8\"") return 8;
    if (d == "'<i4'" || d == "\"<i4\"") return 4;
    return 0;
  });
  const bool wide = f.descr.find("i8") != std::string_view::npos;
  MatrixI64 m(f.rows, f.cols);
  for (Eigen::Index e = 0; e < m.size(); ++e) {
    const std::size_t i = c_order_index(f, e);
    if (wide) {
      std::int64_t v;
      std::memcpy(&v, f.body + 8 * i, 8);
      m.data()[e] = v;
    } else {
      std::int32_t v;
      std::memcpy(&v, f.body + 4 * i, 4);
      m.data()[e] = v;
    }
  }
  return m;
}

}  // namespace posegeo
