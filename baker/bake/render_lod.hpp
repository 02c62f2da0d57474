#pragma once
// A decimated copy of the output mesh for rendering (a LODT section): fewer
// triangles over a subset of the same nodes, so a client blends as usual and
// draws the copy's triangles with the blended positions and normals.

#include <Eigen/Core>

#include <cstdint>

namespace mimik {

using TriangleList = Eigen::Matrix<uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Halfedge collapses (each removes a node; the survivor keeps its position)
// in order of quadric error (Garland & Heckbert 1997, OpenMesh's
// ModQuadric), refusing collapses that flip a triangle's normal by more than
// 60 degrees (ModNormalFlipping) or break the mesh's topology and borders
// (OpenMesh's legality checks), until at most target triangles remain (or no
// collapse is legal). Each connected part (face, eyeballs, inner mouth) is
// decimated alone to its share of target (at least one triangle), so small
// parts are coarsened, not removed; triangles on non-manifold edges are kept
// as they are (their nodes never collapse) and count against target.
// V #V by 3 rest positions (mm), F #F by 3 CCW triangles.
// Deterministic. Throws Error(Input) for target < 1.
TriangleList decimate_for_rendering(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int target);

}  // namespace mimik
