#include "tissue/skull_anchors.hpp"

#include <algorithm>
#include <cmath>

namespace mimik {

namespace {

// range.bone_label with the lips' rule of skull_anchors applied along the cut.
Eigen::MatrixXi lips_bone_labels(const RangeImage& range, const GridCut& lips) {
    Eigen::MatrixXi label = range.bone_label;
    const auto row_of = [&](const char* name, double offset_mm, int fallback) {
        const auto it = range.landmarks.find(name);
        if (it == range.landmarks.end() || !it->second.allFinite()) return fallback;
        return int(std::floor((it->second.y() + offset_mm - range.y0) / range.dy));
    };
    for (size_t k = 0; k < lips.rows.size(); ++k) {
        const int c = int((lips.first_col + int(k)) % range.cols + range.cols) % range.cols, r0 = lips.rows[k];
        if (r0 < 0 || r0 >= range.rows) continue;
        const int top = std::min(range.rows - 1, row_of("subnasale", -2.0, r0));
        const int bottom = std::max(0, row_of("lip_lower", -6.0, r0));
        for (int r = r0 + 1; r <= top && label(r, c) != 1; ++r)
            if (label(r, c) == 2) label(r, c) = 1;
        for (int r = r0 - 1; r >= bottom && label(r, c) != 2; --r)
            if (label(r, c) == 1) label(r, c) = 2;
    }
    return label;
}

}  // namespace

SkullAnchors skull_anchors(const SurfaceMesh& mesh, const RangeImage& range, const GridCut* lips) {
    const int nv = int(mesh.V.rows());
    SkullAnchors a;
    a.skull = mesh.V;
    a.bone = Eigen::VectorXi::Zero(nv);
    a.depth_mm = Eigen::VectorXd::Zero(nv);
    const bool has_bone = range.bone_radius.rows() == range.rows && range.bone_radius.cols() == range.cols;
    const bool has_label = range.bone_label.rows() == range.rows && range.bone_label.cols() == range.cols;
    if (!has_bone) return a;
    // Labels drawn from a region map (scan mode) give way to the lips' cut; a
    // CT's are the bone each ray meets, and its anchor is on that bone.
    const bool from_regions = range.region.rows() == range.rows && range.region.cols() == range.cols;
    const bool by_lips = lips && has_label && from_regions;
    const Eigen::MatrixXi labels = by_lips ? lips_bone_labels(range, *lips) : range.bone_label;
    for (int i = 0; i < nv; ++i) {
        const int r = mesh.ray(i, 0), c = mesh.ray(i, 1);
        const double rb = range.bone_radius(r, c), rs = range.skin_radius(r, c);
        if (!std::isfinite(rb)) continue;
        if (!(rb > 0) || !(rb < rs)) {
            ++a.inverted;
            continue;
        }
        a.skull.row(i) = range.point(r, c, rb).transpose();
        a.depth_mm(i) = rs - rb;
        const int label = has_label ? labels(r, c) : 1;
        a.bone(i) = label == 2 ? 2 : 1;
    }
    if (by_lips)
        for (const SkinCut& cut : mesh.cuts)
            if (cut.name == "mouth")
                for (const auto& [upper, lower] : cut.pairs) {
                    if (a.bone(upper) != 0) a.bone(upper) = 1;
                    if (a.bone(lower) != 0) a.bone(lower) = 2;
                }
    return a;
}

}  // namespace mimik
