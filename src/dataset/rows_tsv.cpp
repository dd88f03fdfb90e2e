#include "posegeo/dataset/rows_tsv.hpp"

#include <charconv>
#include <filesystem>
#include <system_error>

#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"

namespace posegeo {
namespace fs = std::filesystem;
namespace {

// The folder a TSV at `tsv_path` is in, as an absolute path ("" = the current folder).
fs::path tsv_folder(const std::string& tsv_path) {
  std::error_code ec;
  fs::path dir = fs::path(tsv_path).parent_path();
  if (dir.empty()) dir = ".";
  fs::path abs = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  return ec ? fs::absolute(dir).lexically_normal() : abs;
}

// `file` (usable from the current folder) as the TSV at `folder` names it:
// relative to that folder, or absolute where no relative path exists.
std::string as_written(const std::string& file, const fs::path& folder) {
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (ec) abs = fs::absolute(file).lexically_normal();
  const fs::path rel = abs.lexically_relative(folder);
  return rel.empty() ? abs.string() : rel.string();
}

std::string number(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

}  // namespace

void check_tsv_field(std::string_view value, std::string_view what) {
  for (char c : value)
    if (c == '\t' || c == '\n' || c == '\r')
      throw UsageError(std::string(what) + " '" + std::string(value) + "' holds a " +
                       (c == '\t' ? "TAB" : c == '\n' ? "line feed" : "carriage return") +
                       ", which would split its row of a TSV file: rename it");
}

std::vector<RowLabel> row_labels(const PoseSet& set) {
  std::vector<RowLabel> out;
  out.reserve(set.rows.size());
  for (const PoseRow& r : set.rows)
    out.push_back({set.files[r.motion], r.frame, r.time, set.trials[r.motion], set.labels[r.motion]});
  return out;
}

std::string rows_tsv(const std::vector<RowLabel>& rows, const std::string& tsv_path) {
  const fs::path folder = tsv_folder(tsv_path);
  std::string tsv(kRowsHeader);
  tsv += '\n';
  std::string last_file, last_written;  // rows of one motion come together: resolve each file once
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowLabel& r = rows[i];
    if (i == 0 || r.file != last_file) {
      check_tsv_field(r.file, "file name");
      check_tsv_field(r.trial, "trial name");
      check_tsv_field(r.label, "label");
      last_file = r.file;
      last_written = as_written(r.file, folder);
    }
    tsv += std::to_string(i) + '\t' + last_written + '\t' + std::to_string(r.index) + '\t' + number(r.time) + '\t' +
           r.trial + '\t' + r.label + '\n';
  }
  return tsv;
}

std::string rows_tsv(const PoseSet& set, const std::string& tsv_path) { return rows_tsv(row_labels(set), tsv_path); }

std::vector<RowLabel> read_rows_tsv(const std::string& path) { return parse_rows_tsv(read_file(path), path); }

std::vector<RowLabel> parse_rows_tsv(std::string_view text, const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  std::vector<RowLabel> rows;
  long line = 0;
  std::size_t pos = 0;
  std::string last_field, last_resolved;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view row(text.data() + pos, end - pos);
    pos = end + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (line == 1) {
      if (row != kRowsHeader)
        throw InputError(path, line, "expected the header '" + std::string("row<TAB>file<TAB>index<TAB>time<TAB>trial<TAB>label") +
                                         "' (posegeo matrix --labels, knn's PREFIX.rows.tsv)");
      continue;
    }
    if (row.empty()) continue;
    // Five TABs split the six columns; the label is the rest of the line.
    std::string_view f[6];
    std::size_t at = 0;
    int n = 0;
    for (; n < 5; ++n) {
      const std::size_t tab = row.find('\t', at);
      if (tab == std::string_view::npos) break;
      f[n] = row.substr(at, tab - at);
      at = tab + 1;
    }
    if (n < 5)
      throw InputError(path, line, "expected 6 tab-separated columns (row file index time trial label), found " +
                                       std::to_string(n + 1));
    f[5] = row.substr(at);
    long r = -1, idx = -1;
    double time = 0;
    auto whole = [](std::string_view s, long& v) {
      auto [p, e] = std::from_chars(s.data(), s.data() + s.size(), v);
      return e == std::errc() && p == s.data() + s.size() && !s.empty();
    };
    auto [tp, te] = std::from_chars(f[3].data(), f[3].data() + f[3].size(), time);
    if (!whole(f[0], r) || !whole(f[2], idx) || idx < 0)
      throw InputError(path, line, "'row' and 'index' must be whole numbers >= 0");
    if (te != std::errc() || tp != f[3].data() + f[3].size() || f[3].empty())
      throw InputError(path, line, "'time' must be a number, not '" + std::string(f[3]) + "'");
    if (r != static_cast<long>(rows.size()))
      throw InputError(path, line, "row " + std::to_string(r) + " out of order (expected " + std::to_string(rows.size()) + ")");
    if (f[1].empty()) throw InputError(path, line, "empty file name");
    if (f[1] != last_field) {
      last_field = std::string(f[1]);
      const fs::path p(last_field);
      last_resolved = p.is_absolute() ? last_field : (dir / p).lexically_normal().string();
    }
    rows.push_back({last_resolved, idx, time, std::string(f[4]), std::string(f[5])});
  }
  return rows;
}

}  // namespace posegeo
