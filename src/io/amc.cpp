#include "posegeo/io/amc.hpp"

#include <charconv>
#include <climits>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "gzip.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/core/limits.hpp"
#include "text_scan.hpp"

namespace posegeo {
namespace {

using scan::is_space;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// What one AMC line name stands for: the root or a bone, with where its values go.
struct Slot {
  std::string_view name;
  int count = 0;  // values on the line
  int dest = 0;   // bones: first θ column; root: unused
  bool root = false;
};

// Open-addressing table from line names to slots: a few dozen names, probed
// once per line, so a short FNV-1a hash and one memcmp.
class SlotTable {
 public:
  explicit SlotTable(const std::vector<Slot>& slots) {
    std::size_t size = 64;
    while (size < slots.size() * 4) size *= 2;
    mask_ = size - 1;
    table_.assign(size, -1);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      std::size_t h = hash(slots[i].name) & mask_;
      while (table_[h] >= 0) h = (h + 1) & mask_;
      table_[h] = static_cast<int>(i);
    }
  }
  static std::uint32_t hash(std::string_view s) {
    std::uint32_t h = 2166136261u;
    for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
    return h;
  }
  int find(std::string_view s, const std::vector<Slot>& slots) const {
    std::size_t h = hash(s) & mask_;
    for (;;) {
      int i = table_[h];
      if (i < 0) return -1;
      if (slots[i].name.size() == s.size() && std::memcmp(slots[i].name.data(), s.data(), s.size()) == 0) return i;
      h = (h + 1) & mask_;
    }
  }

 private:
  std::vector<int> table_;
  std::size_t mask_ = 0;
};

// The token starting at p (up to whitespace or the end of the line).
inline std::string_view token_at(const char* p, const char* end) {
  const char* q = p;
  while (q < end && *q != '\n' && !is_space(*q)) ++q;
  return {p, static_cast<std::size_t>(q - p)};
}

class AmcParser {
 public:
  AmcParser(std::string_view text, const Skeleton& sk, const std::string& name)
      : text_(scan::strip_bom(text)), sk_(sk), name_(name) {}
  Motion run(double fps);

 private:
  [[noreturn]] void fail(const std::string& msg) const { throw InputError(name_, line_, msg); }
  [[noreturn]] void fail_at(long line, const std::string& msg) const { throw InputError(name_, line, msg); }
  void end_frame();
  [[noreturn]] void count_error(const Slot& s, const char* p, const char* end, int got);

  std::string_view text_;
  const Skeleton& sk_;
  const std::string& name_;
  long line_ = 0;

  std::vector<Slot> slots_;
  std::vector<long> seen_;  // per slot: the frame index it last appeared in
  int required_ = 0;        // slots that must appear in every frame
  int seen_count_ = 0;
  long frame_index_ = -1;   // frames started so far - 1
  long frame_line_ = 0;
  long frame_number_ = 0;
};

void AmcParser::count_error(const Slot& s, const char* p, const char* end, int got) {
  // Count what is really on the line, for the message.
  while (p < end && *p != '\n') {
    while (p < end && is_space(*p)) ++p;
    if (p >= end || *p == '\n') break;
    ++got;
    while (p < end && *p != '\n' && !is_space(*p)) ++p;
  }
  fail("'" + std::string(s.name) + "' has " + std::to_string(got) + " values, expected " + std::to_string(s.count));
}

void AmcParser::end_frame() {
  if (frame_index_ < 0 || seen_count_ == required_) return;
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].count > 0 && seen_[i] != frame_index_)
      fail_at(frame_line_, "frame " + std::to_string(frame_number_) + " has no line for '" +
                               std::string(slots_[i].name) + "'");
}

Motion AmcParser::run(double fps) {
  scan::check_text(text_, name_);
  // Slots: the root (values in the ASF root order), then every bone.
  slots_.push_back({"root", static_cast<int>(sk_.root.order.size()), 0, true});
  for (const Bone& b : sk_.bones)
    slots_.push_back({b.name, static_cast<int>(b.dofs.size()), b.dof_offset, false});
  for (const Slot& s : slots_) required_ += s.count > 0;
  seen_.assign(slots_.size(), -1);
  const SlotTable table(slots_);
  const int dofs = sk_.dofs;
  std::vector<double> theta, root;
  std::vector<long> numbers;
  // Counted against the limit: the text being parsed, the vectors here (old and new
  // buffer while they grow, values and frame numbers) and the Motion they become.
  const double text_bytes = static_cast<double>(text_.size()), frame_bytes = 8.0 * (dofs + 6 + 1);
  std::size_t capacity = 0;  // frames the vectors hold room for
  auto reserve = [&](std::size_t frames) {
    check_memory(text_bytes + frame_bytes * static_cast<double>(capacity + frames),
                 frame_index_ < 0 ? std::string("reading it")
                                  : "reading more than " + std::to_string(frame_index_ + 1) + " frames",
                 name_, line_);
    theta.reserve(frames * dofs);
    root.reserve(frames * 6);
    numbers.reserve(frames);
    capacity = frames;
  };
  int root_dest[6];
  bool root_angle[6];
  for (std::size_t k = 0; k < sk_.root.order.size() && k < 6; ++k) {
    root_dest[k] = sk_.root.order[k];
    root_angle[k] = sk_.root.order[k] >= 3;
  }

  double scale = sk_.degrees ? kDegToRad : 1.0;
  bool header = true;
  double values[6];

  const char* p = text_.data();
  const char* const end = p + text_.size();
  while (p < end) {
    ++line_;
    while (p < end && is_space(*p)) ++p;
    if (p >= end || *p == '\n') {  // blank line
      if (p < end) ++p;
      continue;
    }
    const char c = *p;
    if (c == '#' || (header && c == ':')) {  // comment or header keyword
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      std::string_view kw = scan::trim(std::string_view(p, static_cast<std::size_t>((nl ? nl : end) - p)));
      if (c == ':') {
        if (scan::iequals(kw, ":DEGREES")) scale = kDegToRad;
        else if (scan::iequals(kw, ":RADIANS")) scale = 1.0;
        // :FULLY-SPECIFIED and other header keywords change nothing here.
      }
      p = nl ? nl + 1 : end;
      continue;
    }
    if (c >= '0' && c <= '9') {  // frame number
      const char* q = p;
      while (q < end && *q >= '0' && *q <= '9') ++q;
      long number = 0;
      auto [ptr, ec] = std::from_chars(p, q, number);
      if (ec != std::errc()) fail("frame number out of range: " + scan::quote(token_at(p, end)));
      const char* r = q;
      while (r < end && is_space(*r)) ++r;
      if (r < end && *r != '\n') {
        if (q < end && *q != '\n' && !is_space(*q)) fail("bad frame number: " + scan::quote(token_at(p, end)));
        fail("a frame number line holds only the number, found " + scan::quote(token_at(r, end)) + " after it");
      }
      end_frame();
      if (frame_index_ >= 0) {
        if (number == frame_number_) fail("frame number " + std::to_string(number) + " repeats");
        if (number < frame_number_)
          fail("frame number " + std::to_string(number) + " goes backwards (after " + std::to_string(frame_number_) + ")");
        if (number != frame_number_ + 1)
          fail("frame number " + std::to_string(number) + " skips frames (expected " +
               std::to_string(frame_number_ + 1) + ")");
      } else {
        // Estimate the frame count from the size of the text (bounded by it), within the limit.
        const double est = text_bytes / (16 + 8.0 * (dofs + 6)) + 16;
        const double room = (static_cast<double>(memory_limit()) - text_bytes) / (2 * frame_bytes);
        reserve(static_cast<std::size_t>(std::max(1.0, std::min(est, room))));
      }
      if (frame_index_ + 1 >= INT_MAX) fail("too many frames");
      if (static_cast<std::size_t>(frame_index_ + 1) >= capacity) reserve(2 * capacity);
      header = false;
      ++frame_index_;
      frame_number_ = number;
      frame_line_ = line_;
      seen_count_ = 0;
      theta.resize(theta.size() + dofs, 0.0);
      root.resize(root.size() + 6, 0.0);
      numbers.push_back(number);
      p = r < end ? r + 1 : end;
      continue;
    }
    // A bone (or root) line: name, then values.
    const char* ns = p;
    while (p < end && *p != '\n' && !is_space(*p)) ++p;
    const std::string_view name(ns, static_cast<std::size_t>(p - ns));
    if (name[0] == ':') fail("header keyword " + scan::quote(name) + " after the first frame");
    if (frame_index_ < 0) fail("line for " + scan::quote(name) + " before the first frame number");
    const int si = table.find(name, slots_);
    if (si < 0) fail("unknown bone " + scan::quote(name) + " (not in the skeleton)");
    const Slot& s = slots_[si];
    if (seen_[si] == frame_index_)
      fail("'" + std::string(s.name) + "' appears twice in frame " + std::to_string(frame_number_));
    seen_[si] = frame_index_;
    seen_count_ += s.count > 0;
    for (int k = 0; k < s.count; ++k) {
      while (p < end && is_space(*p)) ++p;
      if (p >= end || *p == '\n') count_error(s, p, end, k);
      const char* b = p;
      if (*b == '+') ++b;
      double v;
      auto [ptr, ec] = std::from_chars(b, end, v);
      if (ec != std::errc() || (ptr < end && *ptr != '\n' && !is_space(*ptr)) || (b != p && *b == '-')) {
        const std::string_view tok = token_at(p, end);
        if (ec == std::errc::result_out_of_range && ptr == p + tok.size()) fail(scan::number_message(scan::Num::out_of_range, tok));
        fail(scan::number_message(scan::Num::not_number, tok));
      }
      if (!std::isfinite(v)) fail(scan::number_message(scan::Num::not_finite, token_at(p, end)));
      p = ptr;
      if (s.root) values[k] = v;
      else theta[static_cast<std::size_t>(frame_index_) * dofs + s.dest + k] = v * scale;
    }
    if (s.root) {
      double* row = root.data() + static_cast<std::size_t>(frame_index_) * 6;
      for (int k = 0; k < s.count; ++k) row[root_dest[k]] = root_angle[k] ? values[k] * scale : values[k];
    }
    while (p < end && is_space(*p)) ++p;
    if (p < end && *p != '\n') count_error(s, p, end, s.count);
    if (p < end) ++p;
  }
  end_frame();

  const long frames = frame_index_ + 1;
  check_memory(text_bytes + frame_bytes * static_cast<double>(capacity + static_cast<std::size_t>(frames)),
               "reading " + std::to_string(frames) + " frames", name_, line_);
  Motion m;
  m.source = name_;
  m.fps = fps;
  m.theta = Eigen::Map<const RowMatrixXd>(theta.data(), frames, dofs);
  m.root = Eigen::Map<const RowMatrixXd>(root.data(), frames, 6);
  m.frame_numbers = std::move(numbers);
  return m;
}

// Degrees whose reading (value · π/180) gives back `rad` exactly, when one exists
// among the neighbours of the nearest decimal; else the closest of them.
double degrees_for(double rad) {
  double d = rad * kRadToDeg;
  if (d * kDegToRad == rad) return d;
  double best = d, best_err = std::abs(d * kDegToRad - rad);
  double up = d, down = d;
  for (int i = 0; i < 8; ++i) {
    up = std::nextafter(up, HUGE_VAL);
    down = std::nextafter(down, -HUGE_VAL);
    for (double c : {up, down}) {
      const double err = std::abs(c * kDegToRad - rad);
      if (err == 0) return c;
      if (err < best_err) {
        best = c;
        best_err = err;
      }
    }
  }
  return best;
}

void append_number(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  out += ' ';
  out.append(buf, ptr);
}

}  // namespace

Motion parse_amc(std::string_view text, const Skeleton& skeleton, const std::string& name, double fps) {
  std::string lf;
  return AmcParser(scan::cr_only_to_lf(text, lf), skeleton, name).run(fps);
}

Motion read_amc(const std::string& path, const Skeleton& skeleton, double fps) {
  const std::string text = read_text_file(path);
  return parse_amc(text, skeleton, path, fps);
}

std::string format_amc(const Motion& motion, const Skeleton& skeleton) {
  if (motion.dofs() != skeleton.dofs)
    throw InputError(motion.source, 0, "motion has " + std::to_string(motion.dofs()) + " dofs, the skeleton " +
                                           std::to_string(skeleton.dofs));
  const bool has_root = motion.root.rows() == motion.frames() && motion.root.cols() == 6;
  // Degrees as the skeleton says, unless an angle is too large to be one in
  // degrees (|θ| > DBL_MAX·π/180, read from a :RADIANS file): then the whole file
  // is written in :RADIANS, so that no value is lost (fuzz finding AMC-1).
  constexpr double kMaxDegreesAngle = std::numeric_limits<double>::max() / kRadToDeg;
  const auto too_large = [&](const auto& a) { return (a.array().abs() > kMaxDegreesAngle).any(); };
  // (No blocks of an empty matrix: Eigen offsets its null data pointer.)
  const bool deg = skeleton.degrees && !(motion.frames() > 0 && too_large(motion.theta)) &&
                   !(has_root && motion.frames() > 0 && too_large(motion.root.rightCols(3)));
  std::string out;
  out.reserve(static_cast<std::size_t>(motion.frames()) * (16 + 12 * (skeleton.dofs + 6)) + 128);
  out += "#!OML:ASF " + (skeleton.source.empty() ? std::string("skeleton.asf") : skeleton.source) + "\n";
  out += "# written by posegeo\n:FULLY-SPECIFIED\n";
  out += deg ? ":DEGREES\n" : ":RADIANS\n";
  for (int f = 0; f < motion.frames(); ++f) {
    out += std::to_string(f + 1);
    out += '\n';
    out += "root";
    for (int c : skeleton.root.order) {
      const double v = has_root ? motion.root(f, c) : 0.0;
      append_number(out, c >= 3 && deg ? degrees_for(v) : v);
    }
    out += '\n';
    for (const Bone& b : skeleton.bones) {
      if (b.dofs.empty()) continue;
      out += b.name;
      for (std::size_t k = 0; k < b.dofs.size(); ++k) {
        const double v = motion.theta(f, b.dof_offset + static_cast<int>(k));
        append_number(out, deg ? degrees_for(v) : v);
      }
      out += '\n';
    }
  }
  return out;
}

void write_amc(const std::string& path, const Motion& motion, const Skeleton& skeleton) {
  std::string text = format_amc(motion, skeleton);
  if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0) text = gz::deflate(text);
  write_file_atomic(path, text);
}

}  // namespace posegeo
