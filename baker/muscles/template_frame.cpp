#include "muscles/template_frame.hpp"

#include "core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <vector>

namespace mimik {

namespace {

bool find_landmark(const Landmarks& lm, const std::string& name, Eigen::Vector3d& out) {
    auto it = lm.find(name);
    if (it != lm.end()) {
        out = it->second;
        return out.allFinite();
    }
    // An eye centre is the mid-point of its canthi when not given.
    for (const char* side : {"l", "r"}) {
        if (name == std::string("eye_center_") + side) {
            auto a = lm.find(std::string("eye_inner_") + side);
            auto b = lm.find(std::string("eye_outer_") + side);
            if (a != lm.end() && b != lm.end()) {
                out = 0.5 * (a->second + b->second);
                return out.allFinite();
            }
        }
    }
    return false;
}

// The point at `fraction` of the polyline's length (its first point when the
// polyline has no length).
Eigen::Vector3d point_along(const std::vector<Eigen::Vector3d>& curve, double fraction) {
    double total = 0;
    for (size_t i = 1; i < curve.size(); ++i) total += (curve[i] - curve[i - 1]).norm();
    double left = fraction * total;
    for (size_t i = 1; i < curve.size(); ++i) {
        const double length = (curve[i] - curve[i - 1]).norm();
        if (left <= length || i + 1 == curve.size())
            return length > 0 ? curve[i - 1] + std::min(1.0, left / length) * (curve[i] - curve[i - 1]) : curve[i - 1];
        left -= length;
    }
    return curve.front();
}

}  // namespace

Eigen::Vector3d landmark_or_fail(const Landmarks& landmarks, const std::string& name,
                                 const std::string& source, const std::string& field) {
    Eigen::Vector3d p;
    if (!find_landmark(landmarks, name, p))
        fail_input(source, field, "the head has no landmark of this name", name);
    return p;
}

TemplateFrame make_template_frame(const Landmarks& landmarks, const std::string& source) {
    const Eigen::Vector3d el = landmark_or_fail(landmarks, "eye_center_l", source, "landmarks");
    const Eigen::Vector3d er = landmark_or_fail(landmarks, "eye_center_r", source, "landmarks");
    TemplateFrame f;
    f.origin = 0.5 * (el + er);
    f.scale_mm = (el - er).norm();
    if (!(f.scale_mm > 10 && f.scale_mm < 200))
        fail_input(source, "landmarks.eye_center_l/eye_center_r",
                   "inter-ocular distance out of range 10..200 mm", std::to_string(f.scale_mm));
    const Eigen::Vector3d x = (el - er) / f.scale_mm;
    Eigen::Vector3d y = Eigen::Vector3d::UnitY() - x.y() * x;
    if (y.norm() < 0.5)
        fail_input(source, "landmarks.eye_center_l/eye_center_r", "the eye axis is nearly vertical");
    y.normalize();
    const Eigen::Vector3d z = x.cross(y);
    f.axes.col(0) = x;
    f.axes.col(1) = y;
    f.axes.col(2) = z;
    return f;
}

Eigen::Vector3d resolve_template_point(const TemplatePoint& point, const Landmarks& landmarks,
                                       const TemplateFrame& frame, const std::string& source,
                                       const std::string& field) {
    Eigen::Vector3d base;
    if (point.landmark == "frame") {
        base = frame.origin;
    } else if (!point.landmark.empty()) {
        base = landmark_or_fail(landmarks, point.landmark, source, field);
    } else {
        std::vector<Eigen::Vector3d> curve = {landmark_or_fail(landmarks, point.between_a, source, field)};
        for (const std::string& name : point.through) {
            Eigen::Vector3d p;
            if (!find_landmark(landmarks, name, p)) {
                curve.resize(1);  // a curve point missing: the chord
                break;
            }
            curve.push_back(p);
        }
        curve.push_back(landmark_or_fail(landmarks, point.between_b, source, field));
        base = point_along(curve, point.fraction);
    }
    return base + frame.scale_mm * (frame.axes * point.offset);
}

}  // namespace mimik
