// The table of measures (metric_table.hpp): the five of conventions.md
// ("Measures") and the registered ones, their names and the --metric list syntax.
#include "posegeo/measures/metric_table.hpp"

#include <algorithm>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>

#include "measures/measure_checks.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"

namespace posegeo {
namespace {

struct Table {
  std::deque<MetricDefinition> rows;  // (a deque: rows stay where they are as it grows)
  std::vector<Metric> ids;
  std::mutex add;
};

Table& table() {
  static Table* t = [] {
    auto* t = new Table;
    auto add = [&](MetricDefinition d) {
      t->ids.push_back(static_cast<Metric>(t->rows.size()));
      t->rows.push_back(std::move(d));
    };
    // In the order of the enum and of conventions.md.
    add({"angle", "|theta_1 - theta_2| (radians)", true, false, BoundFeatures::Theta,
         [](const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec&) {
           detail::check_pose(s, a, "pose a");
           detail::check_pose(s, b, "pose b");
           return angle_distance(a, b);
         }});
    add({"position", "|F(theta_1) - F(theta_2)|: all joint positions, pose only", false, false,
         BoundFeatures::Positions,
         [](const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec&) { return position_distance(s, a, b); }});
    add({"spheres", "per bone, length x the angle between its two directions (product of spheres)", false, false,
         BoundFeatures::BoneVectors,
         [](const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec&) { return spheres_distance(s, a, b); }});
    add({"geodesic-approx", "length in F of the straight line in angles (N segments)", true, true,
         BoundFeatures::Positions, [](const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec& o) {
           return geodesic_approx_distance(s, a, b, o.segments);
         }});
    add({"geodesic", "length of the discrete geodesic on the kinematic manifold (N segments; a trust-region solve)",
         false, true, BoundFeatures::Positions, [](const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec& o) {
           return geodesic(s, a, b, geodesic_options(o)).summary.length;
         }});
    return t;
  }();
  return *t;
}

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

const std::vector<Metric>& all_metrics() { return table().ids; }

const MetricDefinition& metric_definition(Metric m) {
  const auto i = static_cast<std::size_t>(m);
  const Table& t = table();
  if (static_cast<int>(m) < 0 || i >= t.rows.size())
    throw UsageError("metric " + std::to_string(static_cast<int>(m)) + " is not in the table of measures");
  return t.rows[i];
}

std::string_view metric_name(Metric m) {
  const auto i = static_cast<std::size_t>(m);
  if (static_cast<int>(m) < 0 || i >= table().rows.size()) return "unknown";
  return table().rows[i].name;
}

std::string metric_names_text() { return valid_names(false); }

Metric register_metric(MetricDefinition d) {
  if (d.name.empty() || d.name == "all" || d.name.find_first_of(", \t\r\n") != std::string::npos)
    throw UsageError("register_metric: '" + d.name + "' cannot be a --metric name");
  if (!d.pair) throw UsageError("register_metric: '" + d.name + "' has no pair function");
  Table& t = table();
  std::lock_guard<std::mutex> lock(t.add);
  for (const MetricDefinition& r : t.rows)
    if (r.name == d.name) throw UsageError("register_metric: '" + d.name + "' is already a measure");
  const Metric id = static_cast<Metric>(t.rows.size());
  t.rows.push_back(std::move(d));
  t.ids.push_back(id);
  return id;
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
