#include "bake/lip_contact.hpp"

#include "fem/skin_model_from_head.hpp"

#include <algorithm>
#include <vector>

namespace mimik {
namespace {

// Per node, the mean of its triangles' centroids (rest).
Eigen::MatrixXd triangle_side_points(const HeadModel& head) {
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(head.V.rows(), 3);
    std::vector<int> count(size_t(head.V.rows()), 0);
    for (Eigen::Index f = 0; f < head.F.rows(); ++f) {
        const Eigen::RowVector3d c =
            (head.V.row(head.F(f, 0)) + head.V.row(head.F(f, 1)) + head.V.row(head.F(f, 2))) / 3.0;
        for (int k = 0; k < 3; ++k) {
            sum.row(head.F(f, k)) += c;
            ++count[size_t(head.F(f, k))];
        }
    }
    for (Eigen::Index v = 0; v < sum.rows(); ++v)
        if (count[size_t(v)] > 0) sum.row(v) /= double(count[size_t(v)]);
    return sum;
}

}  // namespace

const SkinCut* mouth_cut(const HeadModel& head) {
    for (const SkinCut& c : head.cuts)
        if (c.name == "mouth") return &c;
    return nullptr;
}

double lip_crossing_mm(const HeadModel& head, const Eigen::MatrixXd& field) {
    const SkinCut* cut = mouth_cut(head);
    if (!cut || cut->pairs.empty()) return 0.0;
    const Eigen::MatrixXd side = triangle_side_points(head);
    double worst = 0.0;
    for (const auto& [upper, lower] : cut->pairs) {
        const Eigen::Vector3d n = (side.row(upper) - side.row(lower)).transpose();
        if (n.norm() == 0) continue;
        const double cross = (field.row(lower) - field.row(upper)).dot(n.normalized().transpose());
        worst = std::max(worst, cross);
    }
    return worst;
}

fem::SkinModel lips_tied_model(const HeadModel& head) {
    fem::SkinModel model = fem::skin_model(head);
    const SkinCut* cut = mouth_cut(head);
    if (!cut) return model;
    double k_max = 0;
    for (const Spring& s : head.springs) k_max = std::max(k_max, s.stiffness);
    model.ties = cut->pairs;
    model.tie_stiffness = 1e4 * (k_max > 0 ? k_max : 1.0);
    return model;
}

}  // namespace mimik
