#include "gzip.hpp"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>

#include "posegeo/core/error.hpp"
#include "posegeo/core/limits.hpp"
#include "text_scan.hpp"

namespace posegeo::gz {

std::string inflate(std::string_view data, const std::string& name, std::size_t max_bytes, bool text) {
  // The gzip trailer holds the inflated size (mod 2^32, last member only): a
  // hint that saves regrowing, trusted only up to 16:1 (text motion files
  // compress 3-8:1), so a size field that lies costs at most 16 times the file;
  // beyond that the buffer doubles as the data really inflates.
  std::size_t hint = data.size() * 4;
  if (data.size() >= 18) {
    const auto* t = reinterpret_cast<const unsigned char*>(data.data() + data.size() - 4);
    const std::size_t isize = t[0] | t[1] << 8 | t[2] << 16 | static_cast<std::size_t>(t[3]) << 24;
    if (isize >= data.size()) hint = std::min(isize + 1, data.size() * 16);
  }
  std::string out;
  const std::size_t first = std::min(std::max<std::size_t>(hint, 1u << 16), max_bytes);
  check_memory(static_cast<double>(data.size() + first), "inflating it", name);
  out.resize(first);
  std::size_t have = 0;
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) throw InputError(name, 0, "cannot start gzip decompression");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  std::size_t in_left = data.size();
  auto fail = [&](const std::string& msg) {
    inflateEnd(&zs);
    throw InputError(name, 0, msg);
  };
  for (;;) {
    if (have == out.size()) {
      if (out.size() >= max_bytes) fail("gzip data inflates to more than " + std::to_string(max_bytes >> 20) + " MiB");
      const std::size_t grown = std::min(out.size() * 2, max_bytes);
      try {  // the input, the old buffer and the new one, while it is copied
        check_memory(static_cast<double>(data.size() + out.size() + grown),
                     "inflating more than " + size_text(static_cast<double>(have)), name);
      } catch (...) {
        inflateEnd(&zs);
        throw;
      }
      out.resize(grown);
    }
    // zlib counts in uInt: feed and drain at most 1 GiB at a time.
    const std::size_t chunk = 1u << 30;
    zs.avail_in = static_cast<uInt>(std::min(in_left, chunk));
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + have);
    zs.avail_out = static_cast<uInt>(std::min(out.size() - have, chunk));
    const uInt in_before = zs.avail_in, out_before = zs.avail_out;
    int rc = ::inflate(&zs, Z_NO_FLUSH);
    in_left -= in_before - zs.avail_in;
    const std::size_t before = have;
    have += out_before - zs.avail_out;
    if (text && scan::has_binary(std::string_view(out).substr(before, have - before))) {
      inflateEnd(&zs);
      out.resize(have);
      std::string lf;
      scan::check_text(scan::cr_only_to_lf(out, lf), name);  // throws, naming the byte's line
    }
    if (rc == Z_STREAM_END) {
      // Concatenated members (gzip allows them); trailing zero padding is ignored.
      std::size_t pos = data.size() - in_left;
      std::string_view tail = data.substr(pos);
      if (is_gzip(tail)) {
        if (inflateReset(&zs) != Z_OK) fail("corrupt gzip data");
        continue;
      }
      if (tail.find_first_not_of('\0') != std::string_view::npos) fail("trailing garbage after gzip data");
      break;
    }
    // With room left for output, no progress means the input ended early.
    if (rc == Z_BUF_ERROR) fail("truncated gzip data");
    if (rc != Z_OK) fail(std::string("corrupt gzip data") + (zs.msg ? std::string(": ") + zs.msg : ""));
  }
  inflateEnd(&zs);
  out.resize(have);
  return out;
}

std::string deflate(std::string_view data) {
  if (data.size() > (1ull << 31)) throw std::runtime_error("data too large to gzip in one piece");
  z_stream zs{};
  if (deflateInit2(&zs, 9, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("cannot start gzip compression");
  std::string out;
  out.resize(deflateBound(&zs, static_cast<uLong>(data.size())) + 64);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  int rc = ::deflate(&zs, Z_FINISH);
  std::size_t n = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip compression failed");
  out.resize(n);
  return out;
}

}  // namespace posegeo::gz
