#pragma once
// Small formatting helpers shared by the report's files (report.cpp,
// report_analyses.cpp): numbers that may be missing print as "–".
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace posegeo::experiments::report {

using nlohmann::json;

inline bool has_number(const json& j, const std::string& key) {
  return j.is_object() && j.contains(key) && j[key].is_number();
}

inline std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

inline std::string sci(double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

inline std::string num(const json& j, const std::string& key, int digits = 3) {
  return has_number(j, key) ? fixed(j[key].get<double>(), digits) : "–";
}

inline std::string pct(const json& j, const std::string& key) {
  return has_number(j, key) ? fixed(100 * j[key].get<double>(), 1) + " %" : "–";
}

inline double get(const json& j, const std::string& key) {
  return has_number(j, key) ? j[key].get<double>() : std::nan("");
}

inline std::string list(const json& a) {
  std::string s;
  if (!a.is_array()) return s;
  for (const auto& x : a) {
    if (!s.empty()) s += ", ";
    s += x.is_string() ? x.get<std::string>() : x.dump();
  }
  return s;
}

inline bool skipped_section(std::ostringstream& md, const json& r) {
  if (r.is_object() && r.contains("skipped")) {
    md << "**Skipped:** " << r["skipped"].get<std::string>() << "\n\n";
    return true;
  }
  if (!r.is_object()) {
    md << "**Not run.**\n\n";
    return true;
  }
  return false;
}

inline void figure(std::ostringstream& md, const json& results, const std::string& name, const std::string& caption) {
  const json& f = results.value("figures", json::object());
  bool present = false;
  for (const auto& x : f.value("files", json::array()))
    if (x == "figures/" + name) present = true;
  if (present) md << "![" << caption << "](figures/" << name << ")\n\n*" << caption << "*\n\n";
  else md << "*(" << name << " was not drawn: figures " << f.value("status", std::string("missing")) << ")*\n\n";
}

// "every 10th frame of the 120 Hz recordings" from a frame set's
// source_frame_rates ([{fps, stride, trials}]); `fallback` where it is missing.
inline std::string source_rates(const json& c, const std::string& fallback) {
  const json& r = c.value("source_frame_rates", json::array());
  if (!r.is_array() || r.empty()) return fallback;
  std::string s;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const int stride = r[i].value("stride", 0);
    s += i ? "; " : "";
    s += (stride == 1 ? std::string("every frame") : "every " + std::to_string(stride) + "th frame") + " of the " +
         fixed(get(r[i], "fps"), 0) + " Hz recordings";
    if (r.size() > 1) s += " (" + std::to_string(r[i].value("trials", 0)) + " trials)";
  }
  return s + ", from index 0";
}

// The sections that measure the departures from the paper (report_sections.cpp).
void ratio_departures(std::ostringstream& md, const json& R);
void regularization_section(std::ostringstream& md, const json& R);
void classification_protocols(std::ostringstream& md, const json& cls);
void classification_draws(std::ostringstream& md, const json& R);
void clustering_analyses(std::ostringstream& md, const json& R, const json& clu, const std::string& figure_suffix);
void exact_solves(std::ostringstream& md, const json& R);

}  // namespace posegeo::experiments::report
