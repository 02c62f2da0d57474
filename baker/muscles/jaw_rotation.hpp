#pragma once
// The jaw (Koch et al. 1998, Fig. 11/12): the mandible rotates about the
// temporomandibular axis through both condyles; the tissue springs anchored on
// it move with it and drag the skin, and rigid nodes on the mandible are moved
// by the rotation (prescribed displacements). Opening is a positive angle: the
// axis points from the right condyle to the left one (+x), so by the right-hand
// rule the chin goes down and back.

#include "core/head_model.hpp"
#include "muscles/muscle_template.hpp"

#include <Eigen/Core>

#include <limits>

#include <vector>

namespace mimik {

struct JawAxis {
    Eigen::Vector3d condyle_l = Eigen::Vector3d::Zero();  // mm
    Eigen::Vector3d condyle_r = Eigen::Vector3d::Zero();  // mm
    double reference_deg = 12;  // angle of the baked jaw field
    double max_deg = 30;
    // The lower incisal point (mm), or NaN where unknown (lower_incisal_point).
    Eigen::Vector3d incisal_point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    Eigen::Vector3d direction() const { return (condyle_l - condyle_r).normalized(); }
    Eigen::Vector3d centre() const { return 0.5 * (condyle_l + condyle_r); }
    // The jaw's own frame: direction() toward the subject's left, up() the head
    // frame's +y made perpendicular to it, forward() = direction() x up() (a head
    // turned in its frame keeps its jaw's moves in the face's directions).
    Eigen::Vector3d up() const {
        const Eigen::Vector3d d = direction();
        return (Eigen::Vector3d::UnitY() - d.y() * d).normalized();
    }
    Eigen::Vector3d forward() const { return direction().cross(up()); }
};

// The axis of a head: through the landmarks tmj_l / tmj_r when the head has
// them (condyle centres, e.g. from a CT), else through the template's condyle
// estimate relative to the tragus landmarks. Throws Error(Input) naming the head and a missing landmark.
JawAxis place_jaw(const HeadModel& head, const MuscleTemplate& tmpl);

// The lower incisal point: radius_mm from the condylar axis (Bonwill: 88 mm,
// formats/facial_motion.json jaw.incisal_radius_mm) toward the mid-point of the
// head's lip_upper and lip_lower landmarks; NaN without them.
Eigen::Vector3d lower_incisal_point(const HeadModel& head, const JawAxis& axis, double radius_mm);

// p rotated about the axis by angle_deg (mm).
Eigen::Vector3d rotate_about_jaw_axis(const JawAxis& axis, const Eigen::Vector3d& p, double angle_deg);

// A rigid motion of the mandible: a rotation by angle_deg about the line
// through pivot along axis (right-hand rule), then a translation (mm):
//   p -> pivot + R (p - pivot) + translation
struct MandibleMove {
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit
    double angle_deg = 0;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
};

// The jaw's movements, in the jaw's frame (JawAxis: direction, up, forward):
//   opening        rotation about the condylar axis (AU 26, 27)
//   protrusion     the mandible carried forward by mm (AU 29, jaw thrust): the
//                  condyles' glide down the articular eminence, which the lower
//                  incisors' glide along the upper ones offsets at the front,
//                  is left out (a translation along forward())
//   laterotrusion  toward the subject's left (mm > 0) or right (mm < 0) by mm
//                  at the lower incisal point (AU 30): a rotation about up()
//                  through the working condyle (the one on the
//                  side the jaw moves to), the other condyle orbiting forward,
//                  by the angle that moves the incisal point mm sideways (as
//                  the excursion is measured); without an incisal point it is
//                  taken on Bonwill's equilateral triangle on the condyles.
//                  The small sideways shift of the working condyle (Bennett)
//                  is left out.
MandibleMove jaw_opening(const JawAxis& axis, double angle_deg);
MandibleMove jaw_protrusion(const JawAxis& axis, double mm);
MandibleMove jaw_laterotrusion(const JawAxis& axis, double mm);

struct JawMotion {
    double angle_deg = 0;
    // Per spring of head.springs: where its anchoring moves the spring's node (mm),
    // zero off the mandible. A tissue column fixed to the mandible turns with it, so
    // this is the bone's rigid motion at the node (linearised, the spring then
    // pulls the node toward R x + t), not the anchor's own displacement.
    Eigen::MatrixXd anchor_displacement;  // #springs x 3
    // Per node: the rigid-body displacement of the mandible at the node (mm),
    // zero off the mandible; the prescribed value of rigid mandible nodes.
    Eigen::MatrixXd node_displacement;    // #V x 3
    std::vector<int> mandible_nodes;      // nodes with bone == 2
};

// The exact rotation by angle_deg applied to the mandible's anchors and nodes.
JawMotion jaw_motion(const HeadModel& head, const JawAxis& axis, double angle_deg);
// Any rigid motion of the mandible, applied the same way (angle_deg: the move's).
JawMotion jaw_motion(const HeadModel& head, const MandibleMove& move);

}  // namespace mimik
