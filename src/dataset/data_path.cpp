#include "posegeo/dataset/data_path.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <map>

#include "io/text_scan.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"

namespace posegeo {
namespace {

bool is_dir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool is_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::vector<std::string_view> split_tabs(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  for (;;) {
    std::size_t t = line.find('\t', b);
    out.push_back(line.substr(b, t == std::string_view::npos ? std::string_view::npos : t - b));
    if (t == std::string_view::npos) break;
    b = t + 1;
  }
  return out;
}

}  // namespace

std::string find_data_dir(const std::optional<std::string>& explicit_dir) {
  if (explicit_dir) {
    if (!is_dir(*explicit_dir)) throw InputError(*explicit_dir, 0, "data folder does not exist");
    if (!is_file(*explicit_dir + "/manifest.tsv"))
      throw InputError(*explicit_dir, 0, "data folder has no manifest.tsv");
    return *explicit_dir;
  }
  std::vector<std::string> tried;
  if (const char* env = std::getenv("POSEGEO_DATA"); env && *env) tried.emplace_back(env);
  tried.emplace_back("data/cmu");
  tried.emplace_back("../shared/data/cmu");
  std::string list;
  for (const auto& d : tried) {
    if (is_file(d + "/manifest.tsv")) return d;
    list += (list.empty() ? "" : ", ") + d;
  }
  throw InputError("no CMU data folder with a manifest.tsv found (tried $POSEGEO_DATA, " + list +
                   "); set POSEGEO_DATA or pass --data");
}

std::vector<ManifestEntry> read_manifest(const std::string& dir) {
  const std::string path = dir + "/manifest.tsv";
  const std::string data = read_file(path);
  const std::string_view text = scan::strip_bom(data);
  scan::check_text(text, path);
  scan::Lines lines(text);
  std::string_view line;
  // Header: column names -> index.
  std::map<std::string, std::size_t, std::less<>> col;
  std::size_t ncols = 0;
  while (lines.next(line)) {
    line = scan::trim(line);
    if (line.empty()) continue;
    auto names = split_tabs(line);
    ncols = names.size();
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::string n(scan::trim(names[i]));
      if (!col.emplace(n, i).second)
        throw InputError(path, lines.line(), "column " + scan::quote(n) + " appears twice in the header");
    }
    break;
  }
  const long header_line = lines.line();
  for (const char* req : {"trial", "subject", "file", "asf", "frames"})
    if (!col.count(req))
      throw InputError(path, header_line, std::string("header has no '") + req + "' column");
  auto index = [&](const char* n) -> long {
    auto it = col.find(n);
    return it == col.end() ? -1 : static_cast<long>(it->second);
  };
  const long c_trial = index("trial"), c_subject = index("subject"), c_file = index("file"),
             c_asf = index("asf"), c_frames = index("frames"), c_label = index("label"),
             c_desc = index("description"), c_fps = index("fps");

  std::vector<ManifestEntry> out;
  while (lines.next(line)) {
    // Only a trailing CR is stripped: descriptions may hold spaces.
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (scan::trim(line).empty()) continue;
    auto f = split_tabs(line);
    if (f.size() != ncols)
      throw InputError(path, lines.line(), "line has " + std::to_string(f.size()) + " columns, the header " +
                                               std::to_string(ncols));
    ManifestEntry e;
    e.trial = std::string(scan::trim(f[c_trial]));
    e.subject = std::string(scan::trim(f[c_subject]));
    e.file = std::string(scan::trim(f[c_file]));
    e.asf = std::string(scan::trim(f[c_asf]));
    if (e.trial.empty() || e.file.empty() || e.asf.empty())
      throw InputError(path, lines.line(), "empty trial, file or asf field");
    long frames = 0;
    if (scan::parse_long(scan::trim(f[c_frames]), frames) != scan::Num::ok || frames < 0)
      throw InputError(path, lines.line(), "frames is not a non-negative integer: " + scan::quote(f[c_frames]));
    e.frames = frames;
    if (c_label >= 0) e.label = std::string(scan::trim(f[c_label]));
    if (c_desc >= 0) e.description = std::string(f[c_desc]);
    if (c_fps >= 0) {
      double fps = 0;
      if (scan::parse_double(scan::trim(f[c_fps]), fps) != scan::Num::ok || !(fps > 0))
        throw InputError(path, lines.line(), "fps is not a positive number: " + scan::quote(f[c_fps]));
      e.fps = fps;
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace posegeo
