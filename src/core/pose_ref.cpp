#include "posegeo/pose_ref.hpp"

#include <charconv>

#include "posegeo/error.hpp"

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
  for (char c : index)
    if (c < '0' || c > '9')
      throw UsageError("pose reference '" + shown + "': frame index '" + std::string(index.substr(0, 40)) +
                       "' is not a non-negative integer");
  auto [ptr, ec] = std::from_chars(index.data(), index.data() + index.size(), ref.index);
  if (ec != std::errc() || ptr != index.data() + index.size())
    throw UsageError("pose reference '" + shown + "': frame index is too large");
  ref.file = std::string(file);
  return ref;
}

}  // namespace posegeo
