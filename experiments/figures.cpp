// Figures: the experiments write their data as JSON / .npy into OUT/figures-data;
// experiments/figures.py (matplotlib, /usr/bin/python3) turns them into
// OUT/figures/*.png. A missing interpreter or matplotlib is reported, not fatal.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments.hpp"
#include "posegeo/io/text_file.hpp"

#ifndef POSEGEO_SOURCE_DIR
#define POSEGEO_SOURCE_DIR "."
#endif

namespace posegeo::experiments {
namespace {

// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string tail(const std::string& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  // erase + insert, not "..." + substr: GCC 12 warns (-Warray-bounds) on the latter.
  if (s.size() > max_chars) s.erase(0, s.size() - max_chars).insert(0, "...");
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace

void write_figure_data(const Context& ctx, const std::string& name, const nlohmann::json& value) {
  write_file_atomic(ctx.figures_data_dir + "/" + name, value.dump() + "\n");
}

nlohmann::json make_figures(const Context& ctx, const std::string& out_dir) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("POSEGEO_PYTHON3");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  const std::string script = POSEGEO_SOURCE_DIR "/experiments/figures.py";
  nlohmann::json out = {{"python", python}, {"script", script}};
  std::error_code ec;
  if (!fs::exists(python, ec)) {
    out["status"] = "unavailable";
    out["reason"] = "no Python interpreter at " + python + " (set POSEGEO_PYTHON3); figures not drawn";
    return out;
  }
  if (!fs::exists(script, ec)) {
    out["status"] = "unavailable";
    out["reason"] = "figure script " + script + " not found; figures not drawn";
    return out;
  }
  const std::string log = ctx.figures_data_dir + "/figures.log";
  const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " " + shell_quote(out_dir) +
                          " > " + shell_quote(log) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::vector<std::string> files;
  // Every figure figures.py drew (reproduce cleared the folder before the run).
  for (const auto& f : fs::directory_iterator(out_dir + "/figures", ec))
    if (f.path().extension() == ".png") files.push_back("figures/" + f.path().filename().string());
  std::sort(files.begin(), files.end());
  out["files"] = files;
  if (rc != 0) {
    out["status"] = "failed";
    out["exit_status"] = rc;
    out["reason"] = tail(log, 1500);
  } else {
    out["status"] = "ok";
    const std::string text = tail(log, 1500);
    if (!text.empty()) out["log"] = text;
  }
  return out;
}

}  // namespace posegeo::experiments
