#include "posegeo/io/asf.hpp"

#include <cmath>
#include <numbers>
#include <unordered_map>

#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"
#include "text_scan.hpp"

namespace posegeo {
namespace {

using scan::Num;

struct HierarchyLine {
  long line;
  std::vector<std::string> names;
};

// Parser state for one file; one method per kind of line. No recursion: the
// hierarchy is a list of edges, checked with a union-find.
class AsfParser {
 public:
  AsfParser(std::string_view text, const std::string& name)
      : text_(scan::strip_bom(text)), lines_(scan::strip_bom(text)) {
    sk_.source = name;
  }
  Skeleton run();

 private:
  enum class Section { none, units, root, bonedata, hierarchy, other };

  [[noreturn]] void fail(const std::string& msg) const { throw InputError(sk_.source, lines_.line(), msg); }
  [[noreturn]] void fail_at(long line, const std::string& msg) const { throw InputError(sk_.source, line, msg); }

  double number(scan::Tokens& t, const char* what);
  void numbers(scan::Tokens& t, const char* what, double* out, int n);
  void no_more(scan::Tokens& t, const char* what);
  std::vector<Axis> euler_order(std::string_view tok);

  void section_line(std::string_view key, scan::Tokens& t);
  void units_line(std::string_view key, scan::Tokens& t);
  void root_line(std::string_view key, scan::Tokens& t);
  void bone_line(std::string_view key, scan::Tokens& t);
  void limits_tokens(scan::Tokens& t);
  void end_bone();
  void check_open_blocks(const char* where);
  void link_hierarchy();

  std::string_view text_;
  scan::Lines lines_;
  Skeleton sk_;
  Section section_ = Section::none;
  bool have_bonedata_ = false, have_root_ = false;
  long bonedata_line_ = 0;

  // The bone being read (between begin and end).
  bool in_bone_ = false;
  Bone bone_;
  bool have_name_ = false, have_direction_ = false, have_length_ = false, have_dof_ = false,
       have_limits_ = false;
  long name_line_ = 0;
  // Limits may run over several lines: "(lo hi)" pairs, parentheses anywhere.
  bool in_limits_ = false;
  int limit_state_ = 0;  // 0: expect '(', 1: expect lo, 2: expect hi, 3: expect ')'
  std::vector<std::array<double, 2>> limits_;
  std::unordered_map<std::string, int> by_name_;

  // Hierarchy, linked after the whole file is read (sections may come in any order).
  bool have_hierarchy_ = false, hierarchy_begun_ = false, hierarchy_ended_ = false;
  long hierarchy_line_ = 0;
  std::vector<HierarchyLine> edges_;
};

double AsfParser::number(scan::Tokens& t, const char* what) {
  std::string_view tok;
  if (!t.next(tok)) fail(std::string(what) + ": missing number");
  double v = 0;
  Num st = scan::parse_double(tok, v);
  if (st != Num::ok) fail(std::string(what) + ": " + scan::number_message(st, tok));
  return v;
}

void AsfParser::numbers(scan::Tokens& t, const char* what, double* out, int n) {
  for (int i = 0; i < n; ++i) {
    std::string_view tok;
    if (!t.next(tok))
      fail(std::string(what) + " needs " + std::to_string(n) + " numbers, found " + std::to_string(i));
    Num st = scan::parse_double(tok, out[i]);
    if (st != Num::ok) fail(std::string(what) + ": " + scan::number_message(st, tok));
  }
}

void AsfParser::no_more(scan::Tokens& t, const char* what) {
  std::string_view tok;
  if (t.next(tok)) fail("unexpected " + scan::quote(tok) + " after " + what);
}

std::vector<Axis> AsfParser::euler_order(std::string_view tok) {
  std::vector<Axis> order;
  bool ok = tok.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    char c = tok[i];
    if (c == 'X' || c == 'x') order.push_back(Axis::X);
    else if (c == 'Y' || c == 'y') order.push_back(Axis::Y);
    else if (c == 'Z' || c == 'z') order.push_back(Axis::Z);
    else ok = false;
    if (ok && i > 0 && order[i] == order[i - 1]) ok = false;  // "XXY" is no Euler order
  }
  if (!ok) fail("bad Euler axis order " + scan::quote(tok) + " (expected three of X, Y, Z, like XYZ)");
  return order;
}

void AsfParser::check_open_blocks(const char* where) {
  if (in_bone_)
    fail_at(lines_.line(), std::string(where) + ": bone block begun at line " + std::to_string(bone_.source_line) +
                               " has no 'end'");
  if (section_ == Section::hierarchy && hierarchy_begun_ && !hierarchy_ended_)
    fail_at(lines_.line(), std::string(where) + ": :hierarchy has no 'end'");
}

void AsfParser::section_line(std::string_view key, scan::Tokens& t) {
  check_open_blocks(std::string(key.substr(0, 40)).c_str());
  if (key == ":version" || key == ":documentation") {
    section_ = Section::other;
  } else if (key == ":name") {
    section_ = Section::other;
    sk_.name = std::string(scan::trim(t.rest()));
  } else if (key == ":units") {
    section_ = Section::units;
  } else if (key == ":root") {
    if (have_root_) fail("second :root section");
    have_root_ = true;
    section_ = Section::root;
  } else if (key == ":bonedata") {
    if (have_bonedata_) fail("second :bonedata section");
    have_bonedata_ = true;
    bonedata_line_ = lines_.line();
    section_ = Section::bonedata;
  } else if (key == ":hierarchy") {
    if (have_hierarchy_) fail("second :hierarchy section");
    have_hierarchy_ = true;
    hierarchy_line_ = lines_.line();
    section_ = Section::hierarchy;
  } else {
    section_ = Section::other;  // unknown sections (":skin", ...) are skipped
  }
}

void AsfParser::units_line(std::string_view key, scan::Tokens& t) {
  if (key == "mass") {
    sk_.mass = number(t, "mass");
    no_more(t, "mass");
  } else if (key == "length") {
    sk_.length_unit = number(t, "length");
    if (!(sk_.length_unit > 0)) fail("length unit must be positive");
    no_more(t, "length");
  } else if (key == "angle") {
    std::string_view v;
    if (!t.next(v)) fail("angle: missing 'deg' or 'rad'");
    if (scan::iequals(v, "deg") || scan::iequals(v, "degrees")) sk_.degrees = true;
    else if (scan::iequals(v, "rad") || scan::iequals(v, "radians")) sk_.degrees = false;
    else fail("angle unit must be 'deg' or 'rad', not " + scan::quote(v));
    no_more(t, "angle");
  }
  // Other unit lines (time, ...) carry nothing posegeo uses.
}

void AsfParser::root_line(std::string_view key, scan::Tokens& t) {
  Root& r = sk_.root;
  if (key == "order") {
    static const char* names[6] = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
    r.order.clear();
    bool used[6] = {};
    std::string_view tok;
    while (t.next(tok)) {
      int c = -1;
      for (int i = 0; i < 6; ++i)
        if (scan::iequals(tok, names[i])) c = i;
      if (c < 0) fail("bad root channel " + scan::quote(tok) + " (expected TX TY TZ RX RY RZ)");
      if (used[c]) fail("root channel " + scan::quote(tok) + " appears twice");
      used[c] = true;
      r.order.push_back(c);
    }
    if (r.order.empty()) fail("root order lists no channels");
  } else if (key == "axis") {
    std::string_view tok;
    if (!t.next(tok)) fail("root axis: missing order");
    r.axis_order = euler_order(tok);
    no_more(t, "root axis");
  } else if (key == "position") {
    numbers(t, "root position", r.position.data(), 3);
    no_more(t, "root position");
  } else if (key == "orientation") {
    numbers(t, "root orientation", r.orientation.data(), 3);
    no_more(t, "root orientation");
  } else {
    fail("unknown keyword " + scan::quote(key) + " in :root");
  }
}

void AsfParser::limits_tokens(scan::Tokens& t) {
  // Splits "(-160.0", "20.0)", "(", ")" into parentheses and numbers.
  std::string_view tok;
  while (t.next(tok)) {
    while (!tok.empty()) {
      if (tok[0] == '(') {
        if (limit_state_ != 0) fail("limits: unexpected '('");
        limit_state_ = 1;
        tok.remove_prefix(1);
        continue;
      }
      if (tok[0] == ')') {
        if (limit_state_ != 3) fail("limits: a pair needs two numbers in parentheses, like (-10.0 170.0)");
        limit_state_ = 0;
        tok.remove_prefix(1);
        continue;
      }
      std::size_t n = 0;
      while (n < tok.size() && tok[n] != '(' && tok[n] != ')') ++n;
      std::string_view num = tok.substr(0, n);
      tok.remove_prefix(n);
      if (limit_state_ != 1 && limit_state_ != 2)
        fail("limits: " + scan::quote(num) + " outside parentheses, expected (lo hi)");
      double v = 0;
      Num st = scan::parse_double_or_inf(num, v);
      if (st != Num::ok) fail("limits: " + scan::number_message(st, num));
      if (limit_state_ == 1) {
        limits_.push_back({v, v});
        limit_state_ = 2;
      } else {
        limits_.back()[1] = v;
        if (limits_.back()[0] > v) fail("limits: low " + scan::quote(num) + " above high");
        limit_state_ = 3;
      }
    }
  }
}

void AsfParser::bone_line(std::string_view key, scan::Tokens& t) {
  if (!in_bone_) {
    if (key == "begin") {
      no_more(t, "begin");
      in_bone_ = true;
      bone_ = Bone{};
      bone_.source_line = lines_.line();
      have_name_ = have_direction_ = have_length_ = have_dof_ = have_limits_ = false;
      limits_.clear();
      limit_state_ = 0;
      return;
    }
    fail(scan::quote(key) + " outside a begin/end bone block");
  }
  if (key == "end") {
    no_more(t, "end");
    end_bone();
    return;
  }
  if (key == "begin") fail("'begin' inside the bone block begun at line " + std::to_string(bone_.source_line));
  if (key == "id") {
    std::string_view tok;
    long id = 0;
    if (!t.next(tok)) fail("id: missing number");
    if (scan::parse_long(tok, id) != Num::ok || id < INT32_MIN || id > INT32_MAX)
      fail("id: not an integer: " + scan::quote(tok));
    bone_.id = static_cast<int>(id);
    no_more(t, "id");
  } else if (key == "name") {
    std::string_view tok;
    if (!t.next(tok)) fail("name: missing bone name");
    if (have_name_) fail("second name in a bone block");
    no_more(t, "name");
    bone_.name = std::string(tok);
    if (bone_.name == "root") fail("a bone cannot be named 'root'");
    // An AMC line that starts with a digit is a frame number, with '#' a comment,
    // with ':' a keyword: such a name could be read here but not from the AMC
    // posegeo writes for it, so it is refused where it first appears.
    if ((tok[0] >= '0' && tok[0] <= '9') || tok[0] == '#' || tok[0] == ':')
      fail("bone name " + scan::quote(tok) + " starts with '" + std::string(1, tok[0]) +
           "': an AMC line starting so is a frame number, comment or keyword, not a bone");
    have_name_ = true;
    name_line_ = lines_.line();
  } else if (key == "direction") {
    numbers(t, "direction", bone_.direction.data(), 3);
    no_more(t, "direction");
    have_direction_ = true;
  } else if (key == "length") {
    bone_.length = number(t, "length");
    if (bone_.length < 0) fail("length must not be negative");
    no_more(t, "length");
    have_length_ = true;
  } else if (key == "axis") {
    // The file gives the angles about x, y, z; Bone keeps them in the order's letters.
    double xyz[3];
    numbers(t, "axis", xyz, 3);
    std::string_view tok;
    if (!t.next(tok)) fail("axis needs an Euler order after its 3 angles, like XYZ");
    bone_.axis_order = euler_order(tok);
    for (int i = 0; i < 3; ++i) bone_.axis_angles[i] = xyz[static_cast<int>(bone_.axis_order[i])];
    no_more(t, "axis");
  } else if (key == "dof") {
    if (have_dof_) fail("second dof line in a bone block");
    have_dof_ = true;
    std::string_view tok;
    while (t.next(tok)) {
      Axis a;
      if (scan::iequals(tok, "rx")) a = Axis::X;
      else if (scan::iequals(tok, "ry")) a = Axis::Y;
      else if (scan::iequals(tok, "rz")) a = Axis::Z;
      else if (scan::iequals(tok, "tx") || scan::iequals(tok, "ty") || scan::iequals(tok, "tz") ||
               scan::iequals(tok, "l"))
        fail("dof " + scan::quote(tok) + " is not supported (posegeo reads only the rotational dofs rx ry rz)");
      else
        fail("unknown dof " + scan::quote(tok) + " (expected rx, ry, rz)");
      for (Axis b : bone_.dofs)
        if (a == b) fail("dof " + scan::quote(tok) + " appears twice");
      bone_.dofs.push_back(a);
    }
  } else if (key == "limits") {
    if (have_limits_) fail("second limits line in a bone block");
    have_limits_ = true;
    in_limits_ = true;
    limits_tokens(t);
  } else if (key == "bodymass" || key == "cofmass") {
    // Acclaim extras that posegeo does not use.
  } else {
    fail("unknown keyword " + scan::quote(key) + " in a bone block");
  }
}

void AsfParser::end_bone() {
  in_bone_ = false;
  in_limits_ = false;
  if (limit_state_ != 0) fail("limits: unclosed '(' at the end of the bone block");
  if (!have_name_) fail("bone block begun at line " + std::to_string(bone_.source_line) + " has no name");
  if (!have_direction_) fail("bone '" + bone_.name + "' has no direction");
  if (!have_length_) fail("bone '" + bone_.name + "' has no length");
  if (have_limits_ && limits_.size() != bone_.dofs.size())
    fail("bone '" + bone_.name + "' has " + std::to_string(limits_.size()) + " limits for " +
         std::to_string(bone_.dofs.size()) + " dofs");
  if (have_limits_) bone_.limits = limits_;
  else bone_.limits.assign(bone_.dofs.size(), {-HUGE_VAL, HUGE_VAL});
  if (!by_name_.emplace(bone_.name, static_cast<int>(sk_.bones.size())).second)
    fail_at(name_line_, "duplicate bone '" + bone_.name + "'");
  sk_.bones.push_back(std::move(bone_));
}

void AsfParser::link_hierarchy() {
  const int n = sk_.num_bones();
  std::vector<long> parent_line(n, 0);
  // Union-find over bones: each set is one tree; top[set] is its topmost bone.
  std::vector<int> uf(n), top(n);
  for (int i = 0; i < n; ++i) uf[i] = top[i] = i;
  auto find = [&](int x) {
    int r = x;
    while (uf[r] != r) r = uf[r];
    while (uf[x] != r) {
      int next = uf[x];
      uf[x] = r;
      x = next;
    }
    return r;
  };
  for (const HierarchyLine& h : edges_) {
    auto index = [&](const std::string& nm) {
      auto it = by_name_.find(nm);
      if (it == by_name_.end()) fail_at(h.line, "unknown bone '" + nm + "' in :hierarchy");
      return it->second;
    };
    const bool root_parent = h.names[0] == "root";
    const int p = root_parent ? -1 : index(h.names[0]);
    for (std::size_t k = 1; k < h.names.size(); ++k) {
      if (h.names[k] == "root") fail_at(h.line, "'root' cannot be a child in :hierarchy");
      const int c = index(h.names[k]);
      Bone& b = sk_.bones[c];
      if (parent_line[c] != 0)
        fail_at(h.line, "bone '" + b.name + "' already has a parent (line " + std::to_string(parent_line[c]) + ")");
      if (!root_parent) {
        // c is the top of its tree (it has no parent yet): p under c closes a cycle.
        const int rp = find(p);
        if (top[rp] == c)
          fail_at(h.line, "hierarchy has a cycle through '" + b.name + "' and '" + h.names[0] + "'");
        const int rc = find(c);
        uf[rc] = rp;
      }
      b.parent = p;
      parent_line[c] = h.line;
    }
  }
  for (int i = 0; i < n; ++i)
    if (parent_line[i] == 0)
      fail_at(sk_.bones[i].source_line, "bone '" + sk_.bones[i].name + "' has no parent in :hierarchy");
}

Skeleton AsfParser::run() {
  scan::check_text(text_, sk_.source);
  std::string_view line;
  while (lines_.next(line)) {
    // '#' starts a comment anywhere on a line.
    if (std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    scan::Tokens t(line);
    std::string_view key;
    if (!t.next(key)) continue;
    if (key[0] == ':') {
      in_limits_ = false;
      section_line(key, t);
      continue;
    }
    switch (section_) {
      case Section::none:
        fail(scan::quote(key) + " before the first :section");
      case Section::other:
        break;
      case Section::units:
        units_line(key, t);
        break;
      case Section::root:
        root_line(key, t);
        break;
      case Section::bonedata:
        // Limit pairs continue on lines that start with '(' (or while a pair is open).
        if (in_limits_ && (limit_state_ != 0 || key[0] == '(')) {
          scan::Tokens again(line);
          limits_tokens(again);
          break;
        }
        in_limits_ = false;
        bone_line(key, t);
        break;
      case Section::hierarchy:
        if (!hierarchy_begun_) {
          if (key != "begin") fail("expected 'begin' after :hierarchy, found " + scan::quote(key));
          no_more(t, "begin");
          hierarchy_begun_ = true;
        } else if (hierarchy_ended_) {
          fail("text after the 'end' of :hierarchy: " + scan::quote(key));
        } else if (key == "end") {
          no_more(t, "end");
          hierarchy_ended_ = true;
        } else {
          HierarchyLine h{lines_.line(), {std::string(key)}};
          std::string_view tok;
          while (t.next(tok)) h.names.emplace_back(tok);
          edges_.push_back(std::move(h));
        }
        break;
    }
  }
  check_open_blocks("unexpected end of file");
  if (have_hierarchy_ && !hierarchy_begun_) fail_at(lines_.end_line(), "unexpected end of file: :hierarchy has no 'begin'");
  if (!have_bonedata_) fail_at(lines_.end_line(), "missing :bonedata section");
  if (!have_hierarchy_) fail_at(lines_.end_line(), "missing :hierarchy section");
  if (sk_.bones.empty()) fail_at(bonedata_line_, "no bones in :bonedata");
  link_hierarchy();

  // Root orientation: about x, y, z in the file, in the axis order's letters in Root.
  {
    const Eigen::Vector3d xyz = sk_.root.orientation;
    for (int i = 0; i < 3; ++i) sk_.root.orientation[i] = xyz[static_cast<int>(sk_.root.axis_order[i])];
  }
  if (sk_.degrees) {
    constexpr double k = std::numbers::pi / 180.0;
    sk_.root.orientation *= k;
    for (Bone& b : sk_.bones) {
      b.axis_angles *= k;
      for (auto& l : b.limits) {
        l[0] *= k;
        l[1] *= k;
      }
    }
  }
  sk_.finalize();
  return std::move(sk_);
}

}  // namespace

Skeleton parse_asf(std::string_view text, const std::string& name) {
  std::string lf;
  return AsfParser(scan::cr_only_to_lf(text, lf), name).run();
}

Skeleton read_asf(const std::string& path) {
  const std::string text = read_text_file(path);
  return parse_asf(text, path);
}

}  // namespace posegeo
