#include "posegeo/io/bvh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "gzip.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/core/limits.hpp"
#include "text_scan.hpp"

namespace posegeo {
namespace {

using scan::is_space;
using scan::Num;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// A limit on channels per joint and on joints, so that counts in a file cannot
// make us allocate without bound (CHANNELS needs its names written out anyway).
constexpr int kMaxChannelsPerJoint = 6;

const char* const kChannelNames[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

int channel_index(std::string_view tok) {
  for (int i = 0; i < 6; ++i)
    if (scan::iequals(tok, kChannelNames[i])) return i;
  return -1;
}

// Whitespace-separated tokens over the whole text, with line numbers.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  bool next(std::string_view& tok) {
    while (p_ < end_ && (is_space(*p_) || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ >= end_) return false;
    const char* b = p_;
    while (p_ < end_ && !is_space(*p_) && *p_ != '\n') ++p_;
    tok = std::string_view(b, static_cast<std::size_t>(p_ - b));
    tok_line_ = line_;
    return true;
  }
  // Peeks without consuming.
  bool peek(std::string_view& tok) {
    const char* p = p_;
    long line = line_, tl = tok_line_;
    bool ok = next(tok);
    p_ = p;
    line_ = line;
    tok_line_ = tl;
    return ok;
  }
  // Moves past the end of the current line.
  void skip_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  long tok_line() const { return tok_line_; }
  long line() const { return line_; }
  const char* pos() const { return p_; }
  const char* end() const { return end_; }

 private:
  const char* p_;
  const char* end_;
  long line_ = 1;
  long tok_line_ = 1;
};

class BvhParser {
 public:
  BvhParser(std::string_view text, const std::string& name)
      : text_(scan::strip_bom(text)), ts_(scan::strip_bom(text)) {
    bvh_.source = name;
  }
  BvhMotion run();

 private:
  [[noreturn]] void fail(const std::string& msg) const { throw InputError(bvh_.source, ts_.tok_line(), msg); }
  [[noreturn]] void fail_at(long line, const std::string& msg) const { throw InputError(bvh_.source, line, msg); }
  std::string_view need(const std::string& what) {
    std::string_view tok;
    if (!ts_.next(tok)) fail_at(ts_.line(), "unexpected end of file: expected " + what);
    return tok;
  }
  double number(const char* what) {
    std::string_view tok = need(std::string("a number for ") + what);
    double v = 0;
    Num st = scan::parse_double(tok, v);
    if (st != Num::ok) fail(std::string(what) + ": " + scan::number_message(st, tok));
    return v;
  }
  void open_joint(const std::string& name, bool end_site);
  void hierarchy();
  void motion();

  std::string_view text_;
  TokenStream ts_;
  BvhMotion bvh_;
  std::vector<int> open_;        // joints whose '{' is not closed yet
  std::vector<long> open_line_;  // where they were opened
  std::vector<bool> has_offset_, has_channels_;
};

void BvhParser::open_joint(const std::string& name, bool end_site) {
  std::string_view tok = need("'{'");
  if (tok != "{") fail("expected '{' after " + (end_site ? std::string("End Site") : "joint '" + name + "'") +
                       ", found " + scan::quote(tok));
  BvhJoint j;
  j.name = name;
  j.parent = open_.empty() ? -1 : open_.back();
  j.end_site = end_site;
  j.channel_offset = bvh_.channels;
  j.line = ts_.tok_line();
  open_.push_back(static_cast<int>(bvh_.joints.size()));
  open_line_.push_back(ts_.tok_line());
  bvh_.joints.push_back(std::move(j));
  has_offset_.push_back(false);
  has_channels_.push_back(false);
}

void BvhParser::hierarchy() {
  std::string_view tok;
  if (!ts_.next(tok)) fail_at(1, "empty file");
  if (!scan::iequals(tok, "HIERARCHY")) fail("expected HIERARCHY, found " + scan::quote(tok));
  bool have_root = false;
  for (;;) {
    if (!ts_.next(tok)) {
      if (!open_.empty())
        fail_at(ts_.line(), "unexpected end of file: missing '}' for '" + bvh_.joints[open_.back()].name +
                                "' (opened at line " + std::to_string(open_line_.back()) + ")");
      fail_at(ts_.line(), "unexpected end of file: no MOTION section");
    }
    if (scan::iequals(tok, "ROOT")) {
      if (have_root) fail(open_.empty() ? "a second ROOT (posegeo reads one skeleton per file)" : "ROOT inside a joint");
      have_root = true;
      open_joint(std::string(need("a ROOT name")), false);
    } else if (scan::iequals(tok, "JOINT")) {
      if (open_.empty()) fail(have_root ? "JOINT after the ROOT's closing '}'" : "JOINT before ROOT");
      if (bvh_.joints[open_.back()].end_site) fail("JOINT inside an End Site");
      std::string_view name = need("a JOINT name");
      if (name == "{") fail("JOINT needs a name before '{'");
      open_joint(std::string(name), false);
    } else if (scan::iequals(tok, "End")) {
      std::string_view site = need("'Site'");
      if (!scan::iequals(site, "Site")) fail("expected 'End Site', found 'End " + std::string(site.substr(0, 40)) + "'");
      if (open_.empty()) fail("End Site outside a joint");
      if (bvh_.joints[open_.back()].end_site) fail("End Site inside an End Site");
      open_joint(bvh_.joints[open_.back()].name + "_end", true);
    } else if (scan::iequals(tok, "OFFSET")) {
      if (open_.empty()) fail("OFFSET outside a joint");
      const int j = open_.back();
      if (has_offset_[j]) fail("second OFFSET in '" + bvh_.joints[j].name + "'");
      has_offset_[j] = true;
      for (int k = 0; k < 3; ++k) bvh_.joints[j].offset[k] = number("OFFSET");
    } else if (scan::iequals(tok, "CHANNELS")) {
      if (open_.empty()) fail("CHANNELS outside a joint");
      const int j = open_.back();
      BvhJoint& joint = bvh_.joints[j];
      if (joint.end_site) fail("CHANNELS in an End Site");
      if (has_channels_[j]) fail("second CHANNELS in '" + joint.name + "'");
      has_channels_[j] = true;
      const long channels_line = ts_.tok_line();
      std::string_view ntok = need("a channel count");
      long n = 0;
      if (scan::parse_long(ntok, n) != Num::ok || n < 0 || n > kMaxChannelsPerJoint)
        fail("CHANNELS count must be 0 to 6, not " + scan::quote(ntok));
      bool used[6] = {};
      for (long k = 0; k < n; ++k) {
        std::string_view c;
        const bool more = ts_.peek(c);
        const int ci = more ? channel_index(c) : -1;
        if (ci < 0)
          fail_at(channels_line, "CHANNELS says " + std::to_string(n) + " but lists " + std::to_string(k) +
                                      " channel names" + (more ? " (then " + scan::quote(c) + ")" : ""));
        ts_.next(c);
        if (used[ci]) fail("channel " + scan::quote(c) + " appears twice");
        used[ci] = true;
        joint.channels.push_back(static_cast<BvhChannel>(ci));
      }
      std::string_view c;
      if (ts_.peek(c) && channel_index(c) >= 0) {
        fail_at(channels_line, "CHANNELS says " + std::to_string(n) + " but lists more channel names");
      }
      joint.channel_offset = bvh_.channels;
      bvh_.channels += static_cast<int>(n);
    } else if (tok == "}") {
      if (open_.empty()) fail("unexpected '}' (no joint is open)");
      const int j = open_.back();
      if (!has_offset_[j]) fail("'" + bvh_.joints[j].name + "' has no OFFSET");
      if (j > 0 && !bvh_.joints[j].end_site && !has_channels_[j])
        fail_at(open_line_.back(), "joint '" + bvh_.joints[j].name + "' has no CHANNELS line (write CHANNELS 0 for none)");
      open_.pop_back();
      open_line_.pop_back();
    } else if (tok == "{") {
      fail("unexpected '{'");
    } else if (scan::iequals(tok, "MOTION")) {
      if (!open_.empty())
        fail("MOTION before the '}' of '" + bvh_.joints[open_.back()].name + "' (opened at line " +
             std::to_string(open_line_.back()) + ")");
      if (!have_root) fail("MOTION before any ROOT");
      return;
    } else {
      fail("unexpected " + scan::quote(tok) + " in HIERARCHY");
    }
  }
}

void BvhParser::motion() {
  std::string_view tok = need("'Frames:'");
  const long frames_line = ts_.tok_line();
  long frames = 0;
  std::string_view count;
  if (scan::iequals(tok, "Frames:")) {
    count = need("a frame count");
  } else if (tok.size() > 7 && scan::iequals(tok.substr(0, 7), "Frames:")) {
    count = tok.substr(7);
  } else {
    fail("expected 'Frames:', found " + scan::quote(tok));
  }
  if (scan::parse_long(count, frames) != Num::ok || frames < 0) fail("bad frame count " + scan::quote(count));
  tok = need("'Frame Time:'");
  std::string_view time = need("'Frame Time:'");
  if (!scan::iequals(tok, "Frame") || !scan::iequals(time, "Time:"))
    fail("expected 'Frame Time:', found " + scan::quote(std::string(tok) + " " + std::string(time)));
  const double ft = number("Frame Time");
  if (!(ft > 0)) fail("Frame Time must be positive");
  // The one frame-rate range (limits.hpp), so that 1/ft is a rate posegeo accepts everywhere.
  if (!(ft >= 1 / kMaxFrameRate && ft <= 1 / kMinFrameRate))
    fail("Frame Time " + number_text(ft) + " s is not a frame rate posegeo accepts (between " +
         number_text(1 / kMaxFrameRate) + " and " + number_text(1 / kMinFrameRate) + " s)");
  bvh_.frame_time = ft;
  ts_.skip_line();

  const int nc = bvh_.channels;
  // Frames are counted as they are parsed (a header may lie): the values twice (parsed, then the
  // matrix), with the text they are parsed from.
  const char* p = ts_.pos();
  const char* const end = ts_.end();
  const double text_bytes = static_cast<double>(text_.size());
  const double max_frames =
      std::max(0.0, static_cast<double>(memory_limit()) - text_bytes) / (2.0 * 8 * std::max(nc, 1));
  long line = ts_.line() - 1;
  std::vector<double> values;
  // Reserve from the count only as far as the text could hold it.
  const std::size_t room = static_cast<std::size_t>(end - p) / 2 + 1;
  values.reserve(std::min({static_cast<std::size_t>(frames) * nc, room,
                            static_cast<std::size_t>(std::min(max_frames, 1e15)) * nc}));
  long have = 0;
  while (p < end) {
    ++line;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* le = nl ? nl : end;
    std::string_view ln = scan::trim(std::string_view(p, static_cast<std::size_t>(le - p)));
    p = nl ? nl + 1 : end;
    if (ln.empty()) continue;
    if (have == frames) fail_at(line, "more frame lines than 'Frames: " + std::to_string(frames) + "'");
    if (have == INT_MAX) fail_at(line, "too many frames");
    if (static_cast<double>(have) + 1 > max_frames)
      check_memory(text_bytes + 2.0 * 8 * nc * (static_cast<double>(have) + 1),
                   "reading more than " + std::to_string(have) + " frames", bvh_.source, line);
    scan::Tokens t(ln);
    std::string_view v;
    int k = 0;
    while (t.next(v)) {
      double x = 0;
      Num st = scan::parse_double(v, x);
      if (st != Num::ok) fail_at(line, scan::number_message(st, v));
      if (k < nc) values.push_back(x);
      ++k;
    }
    if (k != nc)
      fail_at(line, "frame line has " + std::to_string(k) + " values, expected " + std::to_string(nc) + " (the CHANNELS)");
    ++have;
  }
  if (nc == 0 && frames > 0)
    fail_at(frames_line, "a BVH without channels cannot hold frames ('Frames: " + std::to_string(frames) + "')");
  if (have < frames)
    fail_at(line < 1 ? 1 : line, "file ends after " + std::to_string(have) + " of " + std::to_string(frames) + " frames");
  bvh_.values.resize(have, nc);
  if (!values.empty()) std::memcpy(bvh_.values.data(), values.data(), values.size() * sizeof(double));
}

BvhMotion BvhParser::run() {
  scan::check_text(text_, bvh_.source);
  hierarchy();
  motion();
  return std::move(bvh_);
}

void append_number(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

}  // namespace

void BvhMotion::lay_out_channels(int frames) {
  channels = 0;
  for (BvhJoint& j : joints) {
    j.channel_offset = channels;
    channels += static_cast<int>(j.channels.size());
  }
  values.resize(frames, channels);
}

int BvhMotion::rotation_dofs() const {
  int n = 0;
  for (std::size_t j = 1; j < joints.size(); ++j)
    for (BvhChannel c : joints[j].channels) n += static_cast<int>(c) >= 3;
  return n;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> BvhMotion::positions(int frame) const {
  if (frame < 0 || frame >= frames()) throw std::out_of_range("BVH frame index out of range");
  const int n = num_joints();
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(n, 3);
  std::vector<Eigen::Matrix3d> R(n);
  std::vector<Eigen::Vector3d> t(n);
  const double* row = values.data() + static_cast<Eigen::Index>(frame) * values.cols();
  for (int j = 0; j < n; ++j) {
    const BvhJoint& jt = joints[j];
    Eigen::Vector3d lt = jt.offset;
    Eigen::Matrix3d lr = Eigen::Matrix3d::Identity();
    for (std::size_t k = 0; k < jt.channels.size(); ++k) {
      const int col = jt.channel_offset + static_cast<int>(k);
      const double v = col < values.cols() ? row[col] : 0.0;
      const int c = static_cast<int>(jt.channels[k]);
      if (c < 3) lt[c] = v;  // Blender's reading: in place of OFFSET (three.js adds it)
      else lr = lr * axis_rotation(static_cast<Axis>(c - 3), v * kDegToRad);  // listed order, left to right
    }
    // File order puts parents first; a bad parent index is treated as the root.
    const int p = jt.parent >= 0 && jt.parent < j ? jt.parent : -1;
    if (p < 0) {
      R[j] = lr;
      t[j] = lt;
    } else {
      R[j] = R[p] * lr;
      t[j] = t[p] + R[p] * lt;
    }
    out.row(j) = t[j].transpose();
  }
  return out;
}

BvhMotion parse_bvh(std::string_view text, const std::string& name) {
  std::string lf;
  return BvhParser(scan::cr_only_to_lf(text, lf), name).run();
}

BvhMotion read_bvh(const std::string& path) {
  const std::string text = read_text_file(path);
  return parse_bvh(text, path);
}

namespace {

// Among the ZXY Euler angles of R = Rz(a)·Rx(b)·Ry(c), the triple nearest `prev` (degrees):
// both Euler branches, (a, b, c) and (a + 180, 180 - b, c + 180), the first and last
// angles unwrapped by multiples of 360 towards `prev`, the middle one kept in
// [-180, 180]. Returns degrees.
Eigen::Vector3d nearest_zxy(const Eigen::Matrix3d& R, const Eigen::Vector3d* prev) {
  // Eigen's decomposition (robust at gimbal lock) gives R = Rz(a)·Rx(b)·Ry(c) with a in [0, 180].
  const Eigen::Vector3d e = R.eulerAngles(2, 0, 1) * kRadToDeg;
  auto wrap180 = [](double x) { return x > 180 ? x - 360 : (x < -180 ? x + 360 : x); };
  const Eigen::Vector3d other(e[0] - 180, wrap180(180 - e[1]), wrap180(e[2] + 180));
  // Without a previous frame: the branch with the middle angle in [-90, 90].
  const Eigen::Vector3d p = std::abs(e[1]) <= 90 ? e : other;
  if (!prev) return p;
  auto toward = [](double x, double target) { return x + 360.0 * std::round((target - x) / 360.0); };
  Eigen::Vector3d best = p;
  double best_d = INFINITY;
  const Eigen::Vector3d branches[2] = {e, other};
  for (const Eigen::Vector3d& q : branches) {
    const Eigen::Vector3d u(toward(q[0], (*prev)[0]), q[1], toward(q[2], (*prev)[2]));
    const double d = (u - *prev).cwiseAbs().sum();
    if (d < best_d) {
      best_d = d;
      best = u;
    }
  }
  return best;
}

}  // namespace

BvhMotion to_bvh(const Motion& motion, const Skeleton& skeleton) {
  if (motion.dofs() != skeleton.dofs)
    throw InputError(motion.source, 0, "motion has " + std::to_string(motion.dofs()) + " dofs, the skeleton " +
                                           std::to_string(skeleton.dofs));
  const int nb = skeleton.num_bones();
  if (static_cast<int>(skeleton.order.size()) != nb) throw InputError(skeleton.source, 0, "skeleton is not finalized");
  const bool has_root = motion.root.rows() == motion.frames() && motion.root.cols() == 6;
  BvhMotion bvh;
  bvh.source = motion.source;
  bvh.frame_time = 1.0 / motion.fps;

  using C = BvhChannel;
  BvhJoint root;
  root.name = "root";
  root.channels = {C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation};
  bvh.joints.push_back(root);
  std::vector<int> children(nb, 0);
  for (const Bone& b : skeleton.bones)
    if (b.parent >= 0) ++children[b.parent];
  // A bone's own frame is a BVH joint's frame (its world rotation R_b = R_parent·C·M·C⁻¹
  // is that joint's global rotation): frame_joint[b], with b's END at end_offset[b] in it.
  // A bone without dofs turns nothing (C·I·C⁻¹ = I), so it shares its parent's frame: it
  // needs no JOINT of its own when its start point is a joint already (a child of the
  // root, or a sibling with a joint of its own starts there too) and it has children to
  // carry its end point. Then its children hang from the parent's joint with the offsets
  // added, which leaves every position where it was. Other bones without dofs (leaves,
  // only children) keep a JOINT with no channels.
  std::vector<int> frame_joint(nb, -1);
  std::vector<Eigen::Vector3d> end_offset(nb, Eigen::Vector3d::Zero());
  std::vector<int> joint_of(nb, -1);  // the bone's own JOINT, -1 where folded
  for (int b : skeleton.order) {
    const Bone& bone = skeleton.bones[b];
    const int pj = bone.parent < 0 ? 0 : frame_joint[bone.parent];
    const Eigen::Vector3d start = bone.parent < 0 ? Eigen::Vector3d::Zero() : end_offset[bone.parent];
    bool fold = false;
    if (bone.dofs.empty() && children[b] > 0) {
      fold = bone.parent < 0;
      for (int s = 0; s < nb && !fold; ++s)
        if (s != b && skeleton.bones[s].parent == bone.parent && bone.parent >= 0 &&
            (!skeleton.bones[s].dofs.empty() || children[s] == 0))
          fold = true;
    }
    if (fold) {
      frame_joint[b] = pj;
      end_offset[b] = start + bone.length * bone.direction;
      continue;
    }
    BvhJoint j;
    j.name = bone.name;
    j.parent = pj;
    j.offset = start;
    if (!bone.dofs.empty()) j.channels = {C::Zrotation, C::Xrotation, C::Yrotation};
    joint_of[b] = frame_joint[b] = static_cast<int>(bvh.joints.size());
    end_offset[b] = bone.length * bone.direction;
    bvh.joints.push_back(j);
    if (children[b] == 0) {
      BvhJoint e;
      e.name = bone.name + "_end";
      e.parent = joint_of[b];
      e.end_site = true;
      e.offset = end_offset[b];
      bvh.joints.push_back(e);
    }
  }
  bvh.lay_out_channels(motion.frames());
  const int nc = bvh.channels;

  // ZXY Euler angles (degrees) of each joint's local rotation, each frame's nearest to
  // the previous frame's, so that the curves are continuous (no 360° wraps or branch
  // flips between frames).
  std::vector<Eigen::Vector3d> prev(nb + 1);
  auto put = [&](int slot, const Eigen::Matrix3d& R, double* out, bool first) {
    prev[slot] = nearest_zxy(R, first ? nullptr : &prev[slot]);
    for (int k = 0; k < 3; ++k) out[k] = prev[slot][k];
  };
  for (int f = 0; f < motion.frames(); ++f) {
    double* row = bvh.values.data() + static_cast<Eigen::Index>(f) * nc;
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    for (int k = 0; k < 3; ++k) row[k] = has_root ? motion.root(f, k) : 0.0;
    for (int c : skeleton.root.order)
      if (c >= 3 && has_root) M = axis_rotation(static_cast<Axis>(c - 3), motion.root(f, c)) * M;
    put(nb, skeleton.root.C * M * skeleton.root.C.transpose(), row + 3, f == 0);
    for (int b = 0; b < nb; ++b) {
      const Bone& bone = skeleton.bones[b];
      if (joint_of[b] < 0 || bone.dofs.empty()) continue;
      const Eigen::Matrix3d Mb = euler_rotation(bone.dofs, motion.theta.row(f).data() + bone.dof_offset);
      put(b, bone.C * Mb * bone.C.transpose(), row + bvh.joints[joint_of[b]].channel_offset, f == 0);
    }
  }
  return bvh;
}

std::string format_bvh(const BvhMotion& bvh) {
  std::string out = "HIERARCHY\n";
  const int n = bvh.num_joints();
  if (n == 0 || bvh.joints[0].parent != -1) throw InputError(bvh.source, 0, "BVH has no root joint");
  int running = 0;
  for (const BvhJoint& jt : bvh.joints) {
    if (!jt.channels.empty() && jt.channel_offset != running) throw InputError(bvh.source, 0, "BVH channel offsets are not in joint order");
    running += static_cast<int>(jt.channels.size());
  }
  if (running != bvh.values.cols() || running != bvh.channels)
    throw InputError(bvh.source, 0, "BVH channel count does not match its values");
  std::vector<int> open;  // joints whose '{' is written but not closed
  // Indentation is capped so that a deep chain does not make the text quadratic.
  auto indent = [&](std::size_t depth) { out.append(std::min<std::size_t>(depth, 32), '\t'); };
  auto close_to = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      indent(open.size());
      out += "}\n";
    }
  };
  for (int j = 0; j < n; ++j) {
    const BvhJoint& jt = bvh.joints[j];
    if (j > 0) {
      if (jt.parent < 0 || jt.parent >= j) throw InputError(bvh.source, 0, "BVH joints are not in file order");
      close_to(jt.parent);
      if (open.empty() || bvh.joints[jt.parent].end_site)
        throw InputError(bvh.source, 0, "BVH joints are not in file order");
    }
    // A name the reader would take apart or refuse is refused here (renaming would break
    // matching by name): one token, not '{'.
    if (!jt.end_site && (jt.name.empty() || jt.name == "{" || jt.name.find_first_of(" \t\r\n\v\f") != std::string::npos))
      throw InputError(bvh.source, 0, "bone '" + jt.name + "' cannot be written to BVH: a BVH joint name is one "
                                      "token (no white space) and not '{'");
    indent(open.size());
    if (j == 0) out += "ROOT " + jt.name + "\n";
    else if (jt.end_site) out += "End Site\n";
    else out += "JOINT " + jt.name + "\n";
    indent(open.size());
    out += "{\n";
    open.push_back(j);
    indent(open.size());
    out += "OFFSET";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, jt.offset[k]);
    }
    out += '\n';
    if (!jt.end_site) {
      indent(open.size());
      out += "CHANNELS " + std::to_string(jt.channels.size());
      for (BvhChannel c : jt.channels) out += std::string(" ") + kChannelNames[static_cast<int>(c)];
      out += '\n';
    }
  }
  close_to(-1);
  out += "MOTION\nFrames: " + std::to_string(bvh.frames()) + "\nFrame Time: ";
  append_number(out, bvh.frame_time);
  out += '\n';
  for (int f = 0; f < bvh.frames(); ++f) {
    for (Eigen::Index c = 0; c < bvh.values.cols(); ++c) {
      if (c > 0) out += ' ';
      append_number(out, bvh.values(f, c));
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const std::string& path, const BvhMotion& bvh) {
  if (!(bvh.frame_time >= 1 / kMaxFrameRate && bvh.frame_time <= 1 / kMinFrameRate))
    throw UsageError(path + ": Frame Time " + number_text(bvh.frame_time) +
                     " s is outside the frame rates posegeo writes and reads (" + number_text(kMinFrameRate) +
                     " to " + number_text(kMaxFrameRate) + " Hz)");
  std::string text = format_bvh(bvh);
  if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0) text = gz::deflate(text);
  write_file_atomic(path, text);
}

}  // namespace posegeo
