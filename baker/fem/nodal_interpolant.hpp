#pragma once
// A C1 interpolant of nodal values: the DOF vector whose values are the given
// nodal values and whose slopes are estimated from the mesh.
//
// Slopes at a node: least-squares fit over its (u,v) neighbourhood (the one-
// ring of every node of its seam group, plus the two-ring where the one-ring has
// fewer than 6 usable nodes) of  f(q) - f(p) = g . r + r^T H r / 2,  r = uv(q) - uv(p):
// quadratic (g, H) where the points allow it, else linear (g; the minimum-norm
// slope where the points are collinear), else zero slope. A known node with at
// most two known neighbours and a free one (on a chain of held nodes by free
// skin: a lid or lip margin) is fitted along the chain, a quadratic in the
// distance along the points' principal direction with no slope across (the
// data hold none), unless the quadratic in (u, v) is determined by them: its
// slope differs from the chain's by no more than the values differ across
// the points (a held region's corner).

#include "fem/dof_map.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mimik::fem {

// values  #V x 3 nodal values (e.g. rest positions or prescribed displacements)
// known   #V or null: only nodes with known[v] != 0 take part (others get zeros)
// returns 3 * dofs.scalar_dofs() coefficients, coordinate c of scalar DOF s at 3 s + c
Eigen::VectorXd nodal_interpolant(const DofMap& dofs, const Eigen::MatrixXd& values,
                                  const std::vector<uint8_t>* known = nullptr);

}  // namespace mimik::fem
