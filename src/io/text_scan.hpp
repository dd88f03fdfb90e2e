#pragma once
// Small scanning helpers shared by the text readers (ASF, AMC, BVH, manifest):
// lines with CRLF tolerance, whitespace tokens, strict number parsing, and the
// checks every reader does first (empty file, binary data). Internal to src/.
#include <string>
#include <string_view>

namespace posegeo::scan {

// Whitespace inside a line ('\r' included, so CRLF and stray CRs vanish).
inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Walks a text line by line; lines are 1-based, the '\n' is not part of a line.
class Lines {
 public:
  explicit Lines(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  // Next line into `out`; false at the end of the text.
  bool next(std::string_view& out);
  long line() const { return line_; }  // number of the line last returned
  // The line an error "at the end of the file" is reported at.
  long end_line() const { return line_ < 1 ? 1 : line_; }

 private:
  const char* p_;
  const char* end_;
  long line_ = 0;
};

// Whitespace-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}
  bool next(std::string_view& tok);
  bool empty();  // true when only whitespace remains
  std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
};

// The text without a leading UTF-8 byte order mark (some editors write one).
inline std::string_view strip_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// The line with leading/trailing whitespace removed.
std::string_view trim(std::string_view s);
bool iequals(std::string_view a, std::string_view b);

enum class Num { ok, not_number, not_finite, out_of_range };
// The whole token must be a finite decimal number ('+' allowed, "1e-014" too).
Num parse_double(std::string_view tok, double& out);
// Like parse_double, but also accepts inf/-inf (ASF limits).
Num parse_double_or_inf(std::string_view tok, double& out);
// A whole-token integer that fits in long.
Num parse_long(std::string_view tok, long& out);
// "not a number: 'x'" etc.; the token is shortened for the message.
std::string number_message(Num status, std::string_view tok);
// 'tok' in quotes, shortened to a readable length.
std::string quote(std::string_view tok);

// Line ends of old Mac files (CR only, no LF anywhere): the text with every CR
// made an LF, in `storage`; any other text is returned as it is. Every reader
// calls it first, so a CR-only file reads like its LF twin.
std::string_view cr_only_to_lf(std::string_view text, std::string& storage);

// True when the bytes hold a control byte other than whitespace (what check_text
// refuses): the readers test each piece as it arrives, so binary input stops at once.
bool has_binary(std::string_view bytes);

// Throws InputError(name, line, ...) for an empty (whitespace only) text or one
// holding control bytes other than whitespace (binary data).
void check_text(std::string_view text, const std::string& name);

}  // namespace posegeo::scan
