#include "muscles/jaw_rotation.hpp"

#include "core/error.hpp"
#include "muscles/template_frame.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace mimik {

JawAxis place_jaw(const HeadModel& head, const MuscleTemplate& tmpl) {
    const std::string src = head.source.empty() ? std::string("head model") : head.source;
    const TemplateFrame frame = make_template_frame(head.landmarks, src);
    JawAxis a;
    // The template's condyle relative to the tragus, or (a head without tragus
    // landmarks, e.g. 68 iBUG points only) relative to the frame.
    auto has = [&](const TemplatePoint& p) {
        return p.landmark == "frame" || (!p.landmark.empty() && head.landmarks.count(p.landmark) &&
                                         head.landmarks.count(mirror_side_name(p.landmark)));
    };
    const TemplatePoint left =
        has(tmpl.jaw.condyle) || !tmpl.jaw.has_fallback ? tmpl.jaw.condyle : tmpl.jaw.condyle_without_tragus;
    TemplatePoint right = left;
    right.landmark = mirror_side_name(right.landmark);
    right.between_a = mirror_side_name(right.between_a);
    right.between_b = mirror_side_name(right.between_b);
    right.offset.x() = -right.offset.x();
    // Condyle centres measured on the head (e.g. from a CT) win over the template's estimate.
    if (head.landmarks.count("tmj_l") && head.landmarks.count("tmj_r")) {
        a.condyle_l = head.landmarks.at("tmj_l");
        a.condyle_r = head.landmarks.at("tmj_r");
    } else {
        a.condyle_l = resolve_template_point(left, head.landmarks, frame, src, "jaw.condyle");
        a.condyle_r = resolve_template_point(right, head.landmarks, frame, src, "jaw.condyle");
    }
    if ((a.condyle_l - a.condyle_r).norm() < 10)
        fail_input(src, "jaw.condyle", "the two condyles are less than 10 mm apart");
    a.reference_deg = tmpl.jaw.reference_deg;
    a.max_deg = tmpl.jaw.max_deg;
    return a;
}

Eigen::Vector3d rotate_about_jaw_axis(const JawAxis& axis, const Eigen::Vector3d& p, double angle_deg) {
    const Eigen::AngleAxisd r(angle_deg * M_PI / 180.0, axis.direction());
    const Eigen::Vector3d c = axis.centre();
    return c + r * (p - c);
}

Eigen::Vector3d MandibleMove::apply(const Eigen::Vector3d& p) const {
    return pivot + Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis) * (p - pivot) + translation;
}

MandibleMove jaw_opening(const JawAxis& axis, double angle_deg) {
    MandibleMove m;
    m.pivot = axis.centre();
    m.axis = axis.direction();
    m.angle_deg = angle_deg;
    return m;
}

MandibleMove jaw_protrusion(const JawAxis& axis, double mm) {
    MandibleMove m;
    m.translation = mm * axis.forward();
    return m;
}

Eigen::Vector3d lower_incisal_point(const HeadModel& head, const JawAxis& axis, double radius_mm) {
    if (!head.landmarks.count("lip_upper") || !head.landmarks.count("lip_lower"))
        return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    const Eigen::Vector3d mouth = 0.5 * (head.landmarks.at("lip_upper") + head.landmarks.at("lip_lower"));
    const Eigen::Vector3d d = axis.direction(), c = axis.centre();
    const Eigen::Vector3d out = (mouth - c) - (mouth - c).dot(d) * d;  // from the axis toward the mouth
    return c + (mouth - c).dot(d) * d + radius_mm * out.normalized();
}

MandibleMove jaw_laterotrusion(const JawAxis& axis, double mm) {
    // About up() through the working condyle: the incisal point, in front of it,
    // goes toward the subject's left for a positive angle.
    MandibleMove m;
    m.pivot = mm >= 0 ? axis.condyle_l : axis.condyle_r;
    m.axis = axis.up();
    // The excursion is measured sideways at the incisors: the angle phi that
    // moves the incisal point, at (side, front) = (x, z) from the working
    // condyle in the jaw's frame, by mm along direction():
    //   z sin phi + x (cos phi - 1) = mm,  phi = asin((mm + x) / r) - atan2(x, z)
    // with r = |(x, z)|. Without an incisal point it lies on Bonwill's
    // equilateral triangle on the condyles.
    const double span = (axis.condyle_l - axis.condyle_r).norm();
    double x = (mm >= 0 ? -0.5 : 0.5) * span, z = std::sqrt(3.0) / 2 * span;
    if (axis.incisal_point.allFinite()) {
        x = (axis.incisal_point - m.pivot).dot(axis.direction());
        z = (axis.incisal_point - m.pivot).dot(axis.forward());
    }
    const double r = std::hypot(x, z);
    m.angle_deg = r > std::abs(mm + x) ? (std::asin((mm + x) / r) - std::atan2(x, z)) * 180.0 / M_PI : 0.0;
    return m;
}

JawMotion jaw_motion(const HeadModel& head, const JawAxis& axis, double angle_deg) {
    return jaw_motion(head, jaw_opening(axis, angle_deg));
}

JawMotion jaw_motion(const HeadModel& head, const MandibleMove& move) {
    JawMotion m;
    m.angle_deg = move.angle_deg;
    m.anchor_displacement = Eigen::MatrixXd::Zero(Eigen::Index(head.springs.size()), 3);
    m.node_displacement = Eigen::MatrixXd::Zero(head.V.rows(), 3);
    const bool labelled = head.bone.size() == head.V.rows();
    for (int i = 0; labelled && i < head.V.rows(); ++i) {
        if (head.bone(i) != 2) continue;
        m.mandible_nodes.push_back(i);
        const Eigen::Vector3d x = head.V.row(i).transpose();
        m.node_displacement.row(i) = (move.apply(x) - x).transpose();
    }
    for (size_t s = 0; s < head.springs.size(); ++s) {
        const Spring& sp = head.springs[s];
        if (!labelled || sp.node < 0 || sp.node >= head.V.rows() || head.bone(sp.node) != 2) continue;
        // The column turns with the bone: its end at the node goes where the bone's
        // rigid motion takes the node (anchor a -> R a + t and rest vector x - a ->
        // R (x - a)), so the spring pulls the node toward R x + t, not toward the
        // moved anchor plus the unturned rest vector.
        m.anchor_displacement.row(Eigen::Index(s)) = m.node_displacement.row(sp.node);
    }
    return m;
}

}  // namespace mimik
