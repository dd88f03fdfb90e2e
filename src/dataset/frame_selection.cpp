#include "posegeo/dataset/frame_selection.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "posegeo/core/error.hpp"
#include "posegeo/core/limits.hpp"

namespace posegeo {
namespace {

std::string shown(std::string_view s) { return std::string(s.substr(0, 60)) + (s.size() > 60 ? "…" : ""); }

long parse_index(std::string_view tok, std::string_view whole) {
  long v = 0;
  auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || end != tok.data() + tok.size())
    throw UsageError("--frames '" + shown(whole) +
                     "': expected 0-based frame indices (\"0,10,20\") or a range A:B (negative counts from the end)");
  return v;
}

// A frame number from the end (−1 = last) as a 0-based index; may stay negative
// or pass the end (the caller says which is wrong).
long resolve(long i, long frames) { return i < 0 ? frames + i : i; }

}  // namespace

FrameSelection parse_frames(std::string_view text) {
  FrameSelection sel;
  if (text.empty()) throw UsageError("--frames: empty (expected \"0,10,20\" or A:B)");
  const auto colon = text.find(':');
  if (colon != std::string_view::npos) {
    const std::string_view a = text.substr(0, colon), b = text.substr(colon + 1);
    if (b.find(':') != std::string_view::npos || b.find(',') != std::string_view::npos ||
        a.find(',') != std::string_view::npos)
      throw UsageError("--frames '" + shown(text) + "': a range is A:B, A: or :B");
    if (!a.empty()) sel.begin = parse_index(a, text);
    if (!b.empty()) sel.end = parse_index(b, text);
    if (!sel.begin) sel.begin = 0;
    return sel;
  }
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    const std::string_view tok = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    sel.indices.push_back(parse_index(tok, text));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return sel;
}

void set_rate(FrameSelection& sel, std::optional<double> fps, std::optional<long> stride) {
  if (fps && stride) throw UsageError("give --fps or --stride, not both");
  if (fps) {
    check_range("--fps", *fps, kMinFrameRate, kMaxFrameRate, "Hz");
    sel.fps = *fps;
  }
  if (stride) {
    if (*stride < 1) throw UsageError("--stride must be a positive integer");
    sel.stride = *stride;
  }
}

std::vector<int> FrameSelection::apply(long frames, double source_fps, const std::string& file) const {
  if (fps > 0 && stride > 0) throw UsageError("give --fps or --stride, not both");
  long step = stride > 0 ? stride : 1;
  if (fps > 0) {
    if (!(std::isfinite(source_fps) && source_fps > 0))
      throw UsageError(file + ": has no frame rate to down-sample from");
    if (fps > source_fps * (1 + 1e-9))
      throw UsageError("--fps " + std::to_string(fps) + " is above the frame rate of " + file + " (" +
                       std::to_string(source_fps) + " Hz): down-sampling cannot add frames");
    const double ratio = source_fps / fps;  // ≥ 1 here, and finite
    step = ratio >= 1e12 ? std::numeric_limits<long>::max() : std::max(1L, std::lround(ratio));
  }
  std::vector<int> out;
  if (!indices.empty()) {
    if (step != 1) throw UsageError("--frames with a list of indices takes no --fps or --stride");
    for (long i : indices) {
      const long r = resolve(i, frames);
      if (r < 0 || r >= frames)
        throw UsageError("--frames: index " + std::to_string(i) + " is outside " + file + " (" +
                         std::to_string(frames) + " frames, indices 0.." + std::to_string(frames - 1) + ")");
      out.push_back(static_cast<int>(r));
    }
    return out;
  }
  long a = begin ? resolve(*begin, frames) : 0;
  long b = end ? resolve(*end, frames) : frames;
  if (begin && (a < 0 || (a >= frames && frames > 0) || (frames == 0 && *begin != 0)))
    throw UsageError("--frames: start " + std::to_string(*begin) + " is outside " + file + " (" +
                     std::to_string(frames) + " frames)");
  a = std::max(a, 0L);
  b = std::min(std::max(b, 0L), frames);
  for (long i = a; i < b; i += step) {
    out.push_back(static_cast<int>(i));
    if (step > b - i) break;  // (no overflow of i + step)
  }
  return out;
}

}  // namespace posegeo
