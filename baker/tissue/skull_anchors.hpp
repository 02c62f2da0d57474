#pragma once
// Every skin node's projection on the bone along its own ray.

#include "core/head_model.hpp"
#include "surface/regular_mesh.hpp"
#include "surface/surface_mesh.hpp"

namespace mimik {

struct SkullAnchors {
    Eigen::MatrixXd skull;      // #V x 3 bone point on the node's ray (mm); the node itself where bone = 0
    Eigen::VectorXi bone;       // #V: 0 no bone under the node, 1 cranium, 2 mandible
    Eigen::VectorXd depth_mm;   // #V skin radius - bone radius along the ray (mm); 0 where bone = 0
    int inverted = 0;           // rays whose bone radius is not inside the skin (ignored: bone = 0)
};

// The ray of node i is (mesh.ray(i, 0), mesh.ray(i, 1)); its anchor is
// range.point(row, col, bone_radius). Rays without a finite bone radius in
// (0, skin radius) give bone = 0. bone_label (when present) gives the label;
// a bone without a label counts as cranium.
//
// With the lips' cut (the GridCut the mesh was opened along, mesh.cuts "mouth")
// and labels drawn from a region map (scan mode: range.region), the lips'
// contact line decides between the jaws: the upper lip hangs from the maxilla,
// the lower lip from the mandible (its muscles and the mentalis arise there).
// In each column of the cut, rays above it labelled mandible are the maxilla's
// up to the first ray labelled cranium, rays below it labelled cranium are the
// mandible's down to the first labelled mandible, within the lips: up to 2 mm
// under the subnasale and down to 6 mm under the lower lip's landmark (the upper
// and lower lip regions of formats/stiffness_database.json; without those
// landmarks only the cut's own nodes are relabelled). Of the cut's doubled nodes
// the upper copy is the maxilla's and the lower the mandible's. The region map
// draws the jaws' border level with the mouth corners: where the contact line
// bows below them, part of the upper lip moved with the jaw (james: the upper
// lip dragged 5.2 mm down at AU 27, the lips parted 42.4 mm), where it bows
// above them part of the lower lip stayed with the maxilla. A CT's labels are
// the bone each ray meets and its anchor lies on that bone (a lower lip ray can
// meet the upper teeth): they are kept.
SkullAnchors skull_anchors(const SurfaceMesh& mesh, const RangeImage& range, const GridCut* lips = nullptr);

}  // namespace mimik
