#pragma once
// The ray grid of a RangeImage as the triangulations see it: the face part's
// selected columns, the rays that are skin, and the grid cells (four valid
// corner rays) that become triangles. Shared by regular_mesh (the face part)
// and back_of_head_mesh (the rest of the circle), so both read the grid alike.

#include "core/head_model.hpp"
#include "surface/regular_mesh.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace mimik {

// theta wrapped to (-pi, pi].
double wrap_angle(double theta);

struct FaceGrid {
    bool full = false;                       // every column and column 0's seam copy (a range of 360 degrees)
    std::vector<std::pair<int, double>> sel;  // J selected (column, theta in radians), increasing theta
    std::vector<uint8_t> left_out;           // rows * cols: 1 for rays inside an opening (not skin)
    std::vector<uint8_t> cell;               // (rows - 1) x (J - 1), row-major: 1 for a kept cell
    int kept = 0;                            // cells kept
    int neck_trimmed = 0;                    // skin rays below the chin left out (trim_neck_border)
    int crown_trimmed = 0;                   // skin rays above the crown's ring left out (trim_crown)
    int rows = 0;
    int J() const { return int(sel.size()); }
    bool has(int r, int j) const { return r >= 0 && j >= 0 && r + 1 < rows && j + 1 < J() && cell[size_t(r) * (J() - 1) + j]; }
};

// Ray (row, column) is skin: a finite radius > 0 outside every opening.
bool skin_ray(const RangeImage& range, const std::vector<uint8_t>& left_out, int row, int col);

// The neck's border made as regular as the ray grid allows: where a column's
// skin ends below the chin landmark, rays are left out (left_out) up to
//  - one level row all round when the neck is whole (a full circle, skin below
//    the chin in every column): the lowest row where the tube is complete;
//  - else the least border that steps by at most one row between neighbouring
//    columns (the upper envelope max over c' of bottom(c') - |c - c'| of the
//    columns' lowest skin rays);
// never above the chin. A head whose neck ends raggedly (a cut mesh met by
// grazing rays, clothing) then ends in a clean ring or a border whose
// triangles each span one row step, not in teeth several rows long. Returns
// the rays left out; none without a chin landmark.
int trim_neck_border(const RangeImage& range, std::vector<uint8_t>& left_out);

// The top of the head cut where the cylinder's rays stop seeing a whole ring:
// on a range image round the full circle, every ray above the highest row in
// which all columns have skin is left out (left_out). A horizontal section of
// the scalp that still surrounds the cylinder's axis is met by every ray of its
// row; above it (the crown, which the axis leaves or which ends) rays graze the
// scalp, hit it on one side only or twice, and their cells are wedges that meet
// at the axis. The skin then ends in one ring round the head, which the crown's
// cap closes (bake/inner_surfaces). Returns the rays left out; none on a range
// image that is not a full circle or has no complete row.
int trim_crown(const RangeImage& range, std::vector<uint8_t>& left_out);

// The face part's cells exactly as regular_mesh triangulates them: columns in
// [theta_min, theta_max] (or all of them, see RegularMeshOptions), cells with
// four skin rays between adjacent angles, bow ties removed, the largest
// edge-connected piece kept. Throws Error(Input) like regular_mesh.
FaceGrid face_grid(const RangeImage& range, const RegularMeshOptions& options);

// Union-find root with path halving.
int find_root(std::vector<int>& parent, int i);

}  // namespace mimik
