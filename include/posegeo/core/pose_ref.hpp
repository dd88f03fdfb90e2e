#pragma once
// `FILE@INDEX` pose references of the command line.
#include <string>
#include <string_view>

namespace posegeo {

struct PoseRef {
  std::string file;
  long index = 0;  // 0-based frame index as stored; negative: from the end (-1 = last)
};

// Parses "FILE@INDEX" or "FILE" (index 0). The last '@' separates the index, so
// file names may contain '@'. Throws UsageError on a malformed reference.
PoseRef parse_pose_ref(std::string_view text);

}  // namespace posegeo
