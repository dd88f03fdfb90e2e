#include "posegeo/core/error.hpp"

#include "utf8.hpp"

namespace posegeo {

namespace detail {

std::size_t utf8_length(std::string_view t, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(t[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n;
  unsigned char lo = 0x80, hi = 0xbf;  // range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3, lo = c == 0xe0 ? 0xa0 : 0x80, hi = c == 0xed ? 0x9f : 0xbf;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4, lo = c == 0xf0 ? 0x90 : 0x80, hi = c == 0xf4 ? 0x8f : 0xbf;
  } else {
    return 0;
  }
  if (i + n > t.size() || b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if ((b(i + k) & 0xc0) != 0x80) return 0;
  return n;
}

std::string printable_utf8(std::string_view t) {
  std::string s;
  s.reserve(t.size());
  for (std::size_t i = 0; i < t.size();) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    const std::size_t n = utf8_length(t, i);
    if (n == 0 || (c < 0x20 && c != '\t') || c == 0x7f) {
      s += '?';
      ++i;
    } else {
      s.append(t.substr(i, n));
      i += n;
    }
  }
  return s;
}

}  // namespace detail

namespace {
std::string format(const std::string& file, long line, const std::string& message) {
  if (file.empty()) return message;
  if (line <= 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}
}  // namespace

// The message quotes bytes of the input (bone names, keywords): it is made
// printable UTF-8 here, once for every reader: the parameter is cleaned in place
// while the base is built, then moved into message_. The file name is the user's
// own and stays as given.
InputError::InputError(std::string file, long line, std::string message)
    : std::runtime_error(format(file, line, message = detail::printable_utf8(message))),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

}  // namespace posegeo
