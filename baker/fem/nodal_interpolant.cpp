#include "fem/nodal_interpolant.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <set>

namespace mimik::fem {
namespace {

struct NodeFit {
    Eigen::Matrix<double, 2, 3> g = Eigen::Matrix<double, 2, 3>::Zero();  // slope of x, y, z
    Eigen::Matrix<double, 3, 3> h = Eigen::Matrix<double, 3, 3>::Zero();  // (uu, uv, vv) of x, y, z
};

NodeFit fit_node(const DofMap& dofs, const Eigen::MatrixXd& values,
                 const std::vector<uint8_t>* known, int master, int source) {
    auto usable = [&](int v) { return known == nullptr || (*known)[v] != 0; };
    const Eigen::MatrixXd& UV = dofs.UV();
    std::vector<Eigen::Vector2d> r;
    std::vector<Eigen::RowVector3d> df;
    std::set<int> used;
    const Eigen::RowVector3d f0 = values.row(source);
    auto add_ring = [&](bool two_ring) {
        for (int c : dofs.seam_group(master)) {
            std::vector<int> ring = dofs.neighbours(c);
            if (two_ring) {
                std::vector<int> more;
                for (int q : ring)
                    for (int q2 : dofs.neighbours(q)) more.push_back(q2);
                ring = more;
            }
            for (int q : ring) {
                if (q == c || dofs.master(q) == master || !usable(q) || used.count(q)) continue;
                used.insert(q);
                r.push_back((UV.row(q) - UV.row(c)).transpose());
                df.push_back(values.row(q) - f0);
            }
        }
    };
    add_ring(false);
    // A candidate for a chain of known nodes by free skin (a held lid or lip
    // margin): at most two known neighbours, and a free one.
    bool free_neighbour = false;
    for (int c : dofs.seam_group(master))
        for (int q : dofs.neighbours(c))
            if (dofs.master(q) != master && !usable(q)) free_neighbour = true;
    const bool chain = known != nullptr && free_neighbour && r.size() <= 2;
    if (r.size() < 6) add_ring(true);
    NodeFit fit;
    const int n = static_cast<int>(r.size());
    if (n < 1) return fit;
    double h2 = 0;
    for (const auto& p : r) h2 += p.squaredNorm();
    const double h = std::sqrt(h2 / n);
    Eigen::MatrixXd A(n, 5);
    Eigen::MatrixXd B(n, 3);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d s = r[i] / h;
        A.row(i) << s.x(), s.y(), 0.5 * s.x() * s.x(), s.x() * s.y(), 0.5 * s.y() * s.y();
        B.row(i) = df[i];
    }
    bool quadratic = false;
    if (n >= 5) {
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
        qr.setThreshold(1e-8);
        if (qr.rank() == 5) {
            const Eigen::MatrixXd x = qr.solve(B);
            fit.g = x.topRows(2) / h;
            fit.h = x.bottomRows(3) / (h * h);
            quadratic = true;
        }
    }
    // On a chain the data is a curve, and only the derivative along it is
    // known. Points along a smooth curve lie nearly on a conic through the node,
    // so a fit in (u, v) is all but undetermined across the curve and turns the
    // values' variation along it into a slope across (on james's smoothed lid
    // margins: a free node thrown 3 m by a blink, 36 mm by a 1 mm gaze unit; the
    // ray grid's stair, two rows of points, had hidden it). Along the curve's
    // direction t (the points' principal axis): f(q) - f(p) = a s + b s^2 / 2,
    // s = r . t, and across it the minimum-norm slope, 0. The quadratic in
    // (u, v) is kept where it is the data's (a held region's corner, whose
    // farther known nodes span the plane): where its slope differs from the
    // chain's by no more than the values differ across the points,
    // |g_quad - g_chain| h <= max |f(q) - f(p)|; an undetermined one differs by
    // orders of magnitude more.
    if (chain && n >= 2) {
        NodeFit along;
        Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
        for (const auto& p : r) S += p * p.transpose() / (h * h);
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(S);
        const Eigen::Vector2d t = eig.eigenvectors().col(1);
        Eigen::MatrixXd A1(n, 2);
        Eigen::MatrixXd B1(n, 3);
        for (int i = 0; i < n; ++i) {
            const double si = r[i].dot(t) / h;
            A1.row(i) << si, 0.5 * si * si;
            B1.row(i) = df[i];
        }
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A1);
        cod.setThreshold(1e-8);
        if (cod.rank() == 2) {
            const Eigen::MatrixXd x = cod.solve(B1);
            along.g = t * x.row(0) / h;
            const Eigen::Vector3d tt(t.x() * t.x(), t.x() * t.y(), t.y() * t.y());
            along.h = tt * x.row(1) / (h * h);
        } else if (cod.rank() == 1) {
            Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> lin(A1.leftCols(1));
            lin.setThreshold(1e-8);
            along.g = t * lin.solve(B1).row(0) / h;
        }
        double range = 0;
        for (int i = 0; i < n; ++i) range = std::max(range, B.row(i).norm());
        if (quadratic && (fit.g - along.g).norm() * h <= range) return fit;
        return along;
    }
    if (quadratic) return fit;
    // Linear; where the points are collinear (a one-node-wide held strip) the
    // minimum-norm solution keeps the slope along them and sets the other to 0.
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A.leftCols(2));
    cod.setThreshold(1e-8);
    if (cod.rank() >= 1) fit.g = cod.solve(B) / h;
    return fit;
}

}  // namespace

Eigen::VectorXd nodal_interpolant(const DofMap& dofs, const Eigen::MatrixXd& values,
                                  const std::vector<uint8_t>* known) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(dofs.scalar_dofs()));
    std::vector<NodeFit> fits(dofs.nodes());
    std::vector<bool> have(dofs.nodes(), false);
    for (int v = 0; v < dofs.nodes(); ++v) {
        if (dofs.master(v) != v) continue;
        int source = -1;
        for (int c : dofs.seam_group(v))
            if (known == nullptr || (*known)[c]) {
                source = c;
                break;
            }
        if (source < 0) continue;
        const int s = dofs.value_dof(v);
        for (int c = 0; c < 3; ++c) a[3 * s + c] = values(source, c);
        if (!dofs.in_mesh(v)) continue;
        fits[v] = fit_node(dofs, values, known, v, source);
        have[v] = true;
        for (int c = 0; c < 3; ++c) {
            a[3 * (s + 1) + c] = fits[v].g(0, c);
            a[3 * (s + 2) + c] = fits[v].g(1, c);
        }
    }
    const Eigen::MatrixXd& UV = dofs.UV();
    for (int e = 0; e < dofs.edges(); ++e) {
        const auto [i, j] = dofs.edge_nodes(e);
        const int mi = dofs.master(i), mj = dofs.master(j);
        if (!have[mi] || !have[mj]) continue;
        const Eigen::Vector2d n = dofs.edge_normal(e);
        const Eigen::Vector2d mid = 0.5 * (UV.row(i) + UV.row(j)).transpose();
        const int s = dofs.edge_dof(e);
        for (int c = 0; c < 3; ++c) {
            double slope = 0;
            for (const auto& [node, m] : {std::pair<int, int>{i, mi}, std::pair<int, int>{j, mj}}) {
                const Eigen::Vector2d d = mid - UV.row(node).transpose();
                const Eigen::Vector3d hh = fits[m].h.col(c);
                Eigen::Matrix2d H;
                H << hh[0], hh[1], hh[1], hh[2];
                slope += 0.5 * (fits[m].g.col(c) + H * d).dot(n);
            }
            a[3 * s + c] = slope;
        }
    }
    return a;
}

}  // namespace mimik::fem
