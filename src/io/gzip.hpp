#pragma once
// gzip in memory (zlib). Internal to src/io.
#include <string>
#include <string_view>

namespace posegeo::gz {

// True when the data starts with the gzip magic bytes 1f 8b.
inline bool is_gzip(std::string_view data) {
  return data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
         static_cast<unsigned char>(data[1]) == 0x8b;
}
// Inflates every gzip member. Throws InputError(name, 0, ...) on corrupt or
// truncated data, or when the output would pass `max_bytes`; the input and the
// output (while it grows, old and new buffer) count against memory_limit(). With
// `text`, the output is checked for binary bytes as it arrives (scan::check_text).
std::string inflate(std::string_view data, const std::string& name, std::size_t max_bytes, bool text = false);
// gzip level 9, no name or time stamp (like `gzip -9 -n`).
std::string deflate(std::string_view data);

}  // namespace posegeo::gz
