#include "geodesic_structure.hpp"

#include <algorithm>
#include <iterator>

namespace posegeo::detail {

// Chains of bones between branchings, each with the dofs on its path from the
// root; a chain joins its parent chain when the bigger products cost less than
// a separate group (kGroupCost, in multiply-adds, stands for a group's overhead).
namespace {

std::vector<RowGroup> row_groups(const Skeleton& s, const std::vector<bool>& in) {
  constexpr double kGroupCost = 2000;
  const int nb = s.num_bones();
  std::vector<int> children(nb, 0), chain(nb, -1), chain_parent;
  for (int b = 0; b < nb; ++b)
    if (s.bones[b].parent >= 0) ++children[s.bones[b].parent];
  std::vector<std::vector<int>> chain_bones;
  for (int b : s.order) {  // parents first
    if (!in[b]) continue;
    const int p = s.bones[b].parent;
    if (p < 0 || children[p] >= 2) {
      chain[b] = static_cast<int>(chain_bones.size());
      chain_bones.emplace_back();
      chain_parent.push_back(p < 0 ? -1 : chain[p]);
    } else {
      chain[b] = chain[p];
    }
    chain_bones[chain[b]].push_back(b);
  }
  const int nc = static_cast<int>(chain_bones.size());
  std::vector<std::vector<int>> rows(nc), cols(nc);
  for (int c = 0; c < nc; ++c) {
    // F's rows of the chain's points (a joint at an earlier one's place has no rows of its own).
    for (int b : chain_bones[c])
      if (s.is_point(b + 1))
        for (int r = 0; r < 3; ++r) rows[c].push_back(3 * s.joint_point[b + 1] + r);
    for (int b = chain_bones[c].back(); b >= 0; b = s.bones[b].parent)
      for (std::size_t q = 0; q < s.bones[b].dofs.size(); ++q)
        cols[c].push_back(s.bones[b].dof_offset + static_cast<int>(q));
    std::sort(cols[c].begin(), cols[c].end());
  }
  // Deepest chains first, so a chain's merged children are in it when it is judged.
  std::vector<bool> merged(nc, false);
  for (int c = nc - 1; c >= 0; --c) {
    const int p = chain_parent[c];
    if (p < 0) continue;
    std::vector<int> joined;
    std::set_union(cols[p].begin(), cols[p].end(), cols[c].begin(), cols[c].end(), std::back_inserter(joined));
    const double u = joined.size(), rp = rows[p].size(), rc = rows[c].size();
    const double cp = cols[p].size(), cc = cols[c].size();
    if (rp * (u * u - cp * cp) + rc * (u * u - cc * cc) > kGroupCost) continue;
    rows[p].insert(rows[p].end(), rows[c].begin(), rows[c].end());
    cols[p] = std::move(joined);
    merged[c] = true;
  }
  std::vector<RowGroup> out;
  for (int c = 0; c < nc; ++c) {
    if (merged[c] || cols[c].empty()) continue;  // a chain without dofs above it does not move
    RowGroup g;
    g.rows = std::move(rows[c]);
    g.cols = std::move(cols[c]);
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace

std::vector<Component> split_at_root(const Skeleton& s) {
  const int nb = s.num_bones();
  std::vector<int> top(nb);
  for (int b : s.order) top[b] = s.bones[b].parent < 0 ? b : top[s.bones[b].parent];  // parents first
  std::vector<Component> out;
  for (int b = 0; b < nb; ++b) {
    if (top[b] != b) continue;
    Component c;
    std::vector<bool> in(nb, false);
    for (int k = 0; k < nb; ++k) {
      if (top[k] != b) continue;
      in[k] = true;
      for (std::size_t q = 0; q < s.bones[k].dofs.size(); ++q)
        c.dofs.push_back(s.bones[k].dof_offset + static_cast<int>(q));
    }
    if (c.dofs.empty()) continue;
    std::sort(c.dofs.begin(), c.dofs.end());
    c.groups = row_groups(s, in);
    for (RowGroup& g : c.groups)
      for (int k : g.cols)
        g.local.push_back(static_cast<int>(std::lower_bound(c.dofs.begin(), c.dofs.end(), k) - c.dofs.begin()));
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace posegeo::detail
