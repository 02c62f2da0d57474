#include "muscles/attached_muscle_force.hpp"

#include "core/error.hpp"
#include "muscles/muscle_force.hpp"
#include "muscles/skin_geometry.hpp"
#include "muscles/sphincter_muscle.hpp"


#include <string>

namespace mimik {
AttachedMuscleForce::AttachedMuscleForce(const HeadModel& head, const PlacedMuscle& muscle)
    : muscle_(muscle), F_(head.F) {
    rest_force_ = muscle_force(head, muscle);
    for (Eigen::Index i = 0; i < rest_force_.rows(); ++i) {
        const double m = rest_force_.row(i).norm();
        if (m == 0) continue;
        nodes_.push_back(static_cast<int>(i));
        magnitude_.push_back(m);
    }
    if (muscle.type == MuscleType::Linear && !nodes_.empty()) {
        const SurfacePoint p = closest_surface_point(head.V, head.F, muscle.insertion);
        insertion_face_ = p.face;
        insertion_barycentric_ = p.barycentric;
        insertion_offset_ = muscle.insertion - p.point;
    }
}

Eigen::MatrixXd AttachedMuscleForce::operator()(const Eigen::MatrixXd& V) const {
    if (V.rows() != rest_force_.rows() || V.cols() != 3)
        fail_input("muscle " + muscle_.name, "deformed positions",
                   "must be #V x 3 (#V = " + std::to_string(rest_force_.rows()) + ")",
                   std::to_string(V.rows()) + " x " + std::to_string(V.cols()));
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(V.rows(), 3);
    if (nodes_.empty()) return f;
    if (muscle_.type == MuscleType::Linear) {
        Eigen::Vector3d insertion = insertion_offset_;
        for (int k = 0; k < 3; ++k) insertion += insertion_barycentric_[k] * V.row(F_(insertion_face_, k)).transpose();
        const Eigen::Vector3d pull = muscle_.origin - insertion;
        const double l = pull.norm();
        if (!(l > 0)) return rest_force_;  // the insertion on its origin: no direction
        const Eigen::Vector3d m = pull / l;
        for (std::size_t k = 0; k < nodes_.size(); ++k) f.row(nodes_[k]) = (magnitude_[k] * m).transpose();
        return f;
    }
    const SkinGeometry g = skin_geometry(V, F_);
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
        const int i = nodes_[k];
        const Eigen::Vector3d N = g.normals.row(i).transpose();
        const SphincterTerms t = sphincter_terms(muscle_, V.row(i).transpose(), N);
        const Eigen::Vector3d tangential = t.direction - t.direction.dot(N) * N;
        const double l = tangential.norm();
        // at the ring's centre the pull has no direction: keep the rest one
        f.row(i) = l > 1e-9 ? Eigen::RowVector3d((magnitude_[k] / l) * tangential.transpose())
                            : Eigen::RowVector3d(rest_force_.row(i));
    }
    return f;
}

}  // namespace mimik
