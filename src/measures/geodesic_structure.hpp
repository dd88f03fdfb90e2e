#pragma once
// Private to src/measures: the structure of the geodesic problem that the
// block-tridiagonal solver exploits (see geodesic_block_tridiagonal.cpp): the
// root's child subtrees, which pose-only F keeps independent, and within each the
// row groups of J, chains of joints that only the dofs above them move.
#include <Eigen/Core>
#include <vector>

#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

// Rows of J that only some of a subtree's dofs move: the joints of a chain of
// bones between two branchings depend on the dofs of the bones from the root to
// the chain's end alone (a chain joins the one above it where that is cheaper).
struct RowGroup {
  std::vector<int> rows, cols;       // rows of F and dofs of θ (global indices)
  std::vector<int> local;            // cols as indices into the subtree's dofs, ascending
  std::vector<Eigen::MatrixXd> J;    // per interior pose: J(rows, cols)
  std::vector<Eigen::VectorXd> Jx;   // per interior pose: J·x for the x at hand
  Eigen::MatrixXd product;           // cols × cols
  Eigen::VectorXd in, out, u;        // cols-, cols-, rows-sized scratch
};

// One subtree of the root that has dofs.
struct Component {
  std::vector<int> dofs;  // ascending
  std::vector<RowGroup> groups;
  // Per interior pose (index n − 1): the Gauss–Newton diagonal block 2JᵀJ and the
  // curvature block S (lower triangles), the off-diagonal −JₙᵀJₙ₊₁, the factor
  // workspace L and Lᵢ⁻¹Bᵢ; gradient Jᵀr, step, H·v.
  std::vector<Eigen::MatrixXd> A, S, B, L, C;
  std::vector<Eigen::VectorXd> g, x, Hv;
  // With bounds: 1 where a variable is free, 0 where it is held, and the held ones' steps.
  std::vector<Eigen::VectorXd> free, fixed;
};

// The subtrees of the root that have dofs, each with its row groups (the
// per-pose workspaces are left empty for the solver to size).
std::vector<Component> split_at_root(const Skeleton& s);

}  // namespace posegeo::detail
