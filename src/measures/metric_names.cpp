// Metric names of conventions.md ("Measures") and the --metric list syntax.
#include <algorithm>
#include <string>

#include "posegeo/error.hpp"
#include "posegeo/measures.hpp"

namespace posegeo {
namespace {

std::string valid_names(bool with_all) {
  std::string s;
  const auto& all = all_metrics();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) s += (i + 1 == all.size() && !with_all) ? " or " : ", ";
    s += metric_name(all[i]);
  }
  if (with_all) s += " or all";
  return s;
}

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n";
  auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

}  // namespace

const std::vector<Metric>& all_metrics() {
  static const std::vector<Metric> all{Metric::Angle, Metric::Position, Metric::Spheres,
                                       Metric::GeodesicApprox, Metric::Geodesic};
  return all;
}

std::string_view metric_name(Metric m) {
  switch (m) {
    case Metric::Angle: return "angle";
    case Metric::Position: return "position";
    case Metric::Spheres: return "spheres";
    case Metric::GeodesicApprox: return "geodesic-approx";
    case Metric::Geodesic: return "geodesic";
  }
  return "unknown";
}

Metric parse_metric(std::string_view name) {
  for (Metric m : all_metrics())
    if (name == metric_name(m)) return m;
  throw UsageError("unknown metric '" + std::string(name) + "' (expected " + valid_names(false) + ")");
}

std::vector<Metric> parse_metric_list(std::string_view list) {
  std::vector<Metric> out;
  auto add = [&](Metric m) {
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  };
  std::size_t start = 0;
  while (true) {
    std::size_t comma = list.find(',', start);
    std::string_view item = trim(list.substr(start, comma == std::string_view::npos ? list.npos : comma - start));
    if (item.empty())
      throw UsageError("empty metric name in '" + std::string(list) + "' (expected a comma list of " +
                       valid_names(true) + ")");
    if (item == "all") {
      for (Metric m : all_metrics()) add(m);
    } else {
      try {
        add(parse_metric(item));
      } catch (const UsageError&) {
        throw UsageError("unknown metric '" + std::string(item) + "' (expected " + valid_names(true) + ")");
      }
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace posegeo
