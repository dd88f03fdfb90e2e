#pragma once
// Which frames of a motion to use: the --frames / --fps / --stride rule of
// conventions.md, parsed and range-checked in one place for the CLI, the
// experiments and Python.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posegeo {

struct FrameSelection {
  // --frames: a comma list of indices ("0,10,20") or a range "A:B", "A:", ":B"
  // (A ≤ i < B, B past the end clipped). Negative numbers count from the end
  // (-1 = the last frame), as in Python.
  std::vector<long> indices;
  std::optional<long> begin, end;
  double fps = 0;  // --fps F: every round(source_fps / F)-th frame of the range; 0 = all
  long stride = 0; // --stride K: every K-th; 0 = all (not with fps)

  bool empty() const { return indices.empty() && !begin && !end && fps == 0 && stride == 0; }
  // The 0-based frame indices of a motion of `frames` frames at `source_fps`.
  // Throws UsageError naming `file` when the request cannot be met: an index or
  // range start past the end, an --fps above the source rate, fps with stride.
  std::vector<int> apply(long frames, double source_fps, const std::string& file) const;
};

// Parses the text of --frames (either form); throws UsageError on anything else.
FrameSelection parse_frames(std::string_view text);

// Checks --fps and --stride values (positive, finite, not both) into `sel`.
void set_rate(FrameSelection& sel, std::optional<double> fps, std::optional<long> stride);

}  // namespace posegeo
