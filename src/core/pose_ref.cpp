#include "posegeo/core/pose_ref.hpp"

#include <charconv>

#include "posegeo/core/error.hpp"

namespace posegeo {

PoseRef parse_pose_ref(std::string_view text) {
  const std::string shown(text.substr(0, 200));
  if (text.empty()) throw UsageError("empty pose reference (expected FILE or FILE@INDEX)");
  PoseRef ref;
  const std::size_t at = text.rfind('@');
  if (at == std::string_view::npos) {
    ref.file = std::string(text);
    return ref;
  }
  const std::string_view file = text.substr(0, at), index = text.substr(at + 1);
  if (file.empty()) throw UsageError("pose reference '" + shown + "' has no file before '@'");
  if (index.empty()) throw UsageError("pose reference '" + shown + "' has no frame index after '@'");
  // Digits, or '-' and digits: a frame counted from the end (-1 = the last).
  const std::string_view digits = index.front() == '-' ? index.substr(1) : index;
  bool ok = !digits.empty();
  for (char c : digits) ok = ok && c >= '0' && c <= '9';
  if (!ok)
    throw UsageError("pose reference '" + shown + "': frame index '" + std::string(index.substr(0, 40)) +
                     "' is not an integer (0-based, or negative from the end)");
  auto [ptr, ec] = std::from_chars(index.data(), index.data() + index.size(), ref.index);
  if (ec != std::errc() || ptr != index.data() + index.size())
    throw UsageError("pose reference '" + shown + "': frame index is too large");
  ref.file = std::string(file);
  return ref;
}

}  // namespace posegeo
