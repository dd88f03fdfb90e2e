#include "text_scan.hpp"

#include "core/utf8.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "posegeo/core/error.hpp"

namespace posegeo::scan {

bool Lines::next(std::string_view& out) {
  if (p_ >= end_) return false;
  const char* nl = static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
  const char* stop = nl ? nl : end_;
  out = std::string_view(p_, static_cast<std::size_t>(stop - p_));
  p_ = nl ? nl + 1 : end_;
  ++line_;
  return true;
}

bool Tokens::next(std::string_view& tok) {
  std::size_t i = 0, n = rest_.size();
  while (i < n && is_space(rest_[i])) ++i;
  if (i == n) {
    rest_ = {};
    return false;
  }
  std::size_t j = i;
  while (j < n && !is_space(rest_[j])) ++j;
  tok = rest_.substr(i, j - i);
  rest_ = rest_.substr(j);
  return true;
}

bool Tokens::empty() {
  std::size_t i = 0;
  while (i < rest_.size() && is_space(rest_[i])) ++i;
  rest_ = rest_.substr(i);
  return rest_.empty();
}

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

Num parse_double(std::string_view tok, double& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '-' || *b == '+')) return Num::not_number;
  }
  if (b == e) return Num::not_number;
  auto [ptr, ec] = std::from_chars(b, e, out);
  if (ec == std::errc::result_out_of_range) return ptr == e ? Num::out_of_range : Num::not_number;
  if (ec != std::errc() || ptr != e) return Num::not_number;
  if (!std::isfinite(out)) return Num::not_finite;
  return Num::ok;
}

Num parse_double_or_inf(std::string_view tok, double& out) {
  std::string_view t = tok;
  double sign = 1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    sign = t[0] == '-' ? -1 : 1;
    t.remove_prefix(1);
  }
  if (iequals(t, "inf") || iequals(t, "infinity")) {
    out = sign * HUGE_VAL;
    return Num::ok;
  }
  return parse_double(tok, out);
}

Num parse_long(std::string_view tok, long& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  if (b == e || *b == '+') return Num::not_number;
  auto [ptr, ec] = std::from_chars(b, e, out);
  if (ec == std::errc::result_out_of_range) return Num::out_of_range;
  if (ec != std::errc() || ptr != e) return Num::not_number;
  return Num::ok;
}

std::string quote(std::string_view tok) {
  constexpr std::size_t kMax = 40;
  // At most kMax bytes, cut at a character boundary (a byte that is not UTF-8
  // counts as one); printable_utf8 makes the rest printable UTF-8, and a token's
  // tab is shown as '?' like the other control bytes.
  std::size_t cut = 0;
  while (cut < tok.size() && cut < kMax) cut += std::max<std::size_t>(1, detail::utf8_length(tok, cut));
  std::string s = detail::printable_utf8(tok.substr(0, cut));
  std::replace(s.begin(), s.end(), '\t', '?');
  return "'" + s + (cut < tok.size() ? "...'" : "'");
}

std::string number_message(Num status, std::string_view tok) {
  switch (status) {
    case Num::not_finite: return "not a finite number: " + quote(tok);
    case Num::out_of_range: return "number out of range: " + quote(tok);
    default: return "not a number: " + quote(tok);
  }
}

std::string_view cr_only_to_lf(std::string_view text, std::string& storage) {
  if (text.find('\n') != std::string_view::npos || text.find('\r') == std::string_view::npos) return text;
  storage.assign(text);
  for (char& c : storage)
    if (c == '\r') c = '\n';
  return storage;
}

namespace {
// A control byte that is not whitespace: binary data.
inline bool bad(unsigned char c) { return c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f'; }
}  // namespace

bool has_binary(std::string_view text) {
  int hits = 0;  // branch-free (vectorises)
  for (unsigned char c : text) hits |= bad(c);
  return hits != 0;
}

void check_text(std::string_view text, const std::string& name) {
  // One branch-free pass per block (vectorises), the exact place only on failure.
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  constexpr std::size_t kBlock = 4096;
  bool any_text = false;
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t e = b + kBlock < n ? b + kBlock : n;
    int hits = 0;
    for (std::size_t i = b; i < e; ++i) hits |= bad(s[i]);
    if (hits) {
      std::size_t i = b;
      while (!bad(s[i])) ++i;
      long line = 1;
      for (std::size_t k = 0; k < i; ++k) line += s[k] == '\n';
      char msg[64];
      std::snprintf(msg, sizeof msg, "not a text file (byte 0x%02x)", s[i]);
      throw InputError(name, line, msg);
    }
    if (!any_text)
      for (std::size_t i = b; i < e && !any_text; ++i) any_text = !is_space(static_cast<char>(s[i])) && s[i] != '\n';
  }
  if (!any_text) throw InputError(name, 1, "empty file");
}

}  // namespace posegeo::scan
