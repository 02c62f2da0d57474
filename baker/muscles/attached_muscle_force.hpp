#pragma once
// A muscle's nodal forces on the deformed skin, for the nonlinear skin
// (bake/nonlinear_fields.hpp): the follower load of issue 12.
//
// A muscle is attached to the tissue it lies in, so its pull stays on the
// skin it was put on. Each node keeps the force it takes at rest
// (muscle_force.hpp: a linear muscle's share Theta1 Theta2 A_i of F_j, a
// ring's A_i Theta_s P_i d_i scaled to its closing force); only the
// directions follow the deformation:
//   linear  every node pulls along the deformed fibre, from the insertion
//           carried by its skin to the origin on the bone: the insertion is
//           the skin's closest point to m_A at rest (a triangle and barycentric
//           coordinates; m_A's offset from it kept), so its pull m =
//           (m_U - m_A) / |m_U - m_A| becomes (m_U - m_A(x)) / |m_U - m_A(x)|;
//   ring    every node pulls with its rest magnitude along the ring's pull at
//           its deformed position (sphincter_terms' d_i), projected on the
//           deformed skin's tangent plane.
// Evaluating the muscle's region at the deformed positions instead (the
// placement's rule, muscle_force at V) would move the pull onto whatever
// skin slides into the region: for a muscle pulling its insertion 5-10 mm
// toward its origin the load then changes from iterate to iterate and Newton
// cycles (measured on the phantom: the relative residual stayed at 1e-2 for
// 40 steps). At the rest shape the forces are muscle_force's.

#include "core/head_model.hpp"
#include "muscles/place_muscles.hpp"

#include <Eigen/Core>

#include <vector>

namespace mimik {

class AttachedMuscleForce {
public:
    // head: the rest skin (V, F, rigid); the muscle's rest forces are taken there.
    AttachedMuscleForce(const HeadModel& head, const PlacedMuscle& muscle);

    // #V x 3 nodal forces (N, unit activation) on the skin at positions V (#V x 3 mm).
    Eigen::MatrixXd operator()(const Eigen::MatrixXd& V) const;

    const Eigen::MatrixXd& rest_force() const { return rest_force_; }

private:
    PlacedMuscle muscle_;
    Eigen::MatrixXi F_;
    std::vector<int> nodes_;        // nodes with a force at rest
    std::vector<double> magnitude_; // |f_i| at rest, per entry of nodes_
    Eigen::MatrixXd rest_force_;    // #V x 3
    // linear: the insertion's triangle, barycentric coordinates, and m_A's
    // offset from that skin point (mm)
    int insertion_face_ = -1;
    Eigen::Vector3d insertion_barycentric_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d insertion_offset_ = Eigen::Vector3d::Zero();
};

}  // namespace mimik
