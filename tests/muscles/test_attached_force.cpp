// The muscles' forces on deformed skin for the nonlinear skin
// (muscles/attached_muscle_force.hpp): at rest they are muscle_force's; when
// the skin moves, the pull stays on the nodes it was put on and only its
// direction follows.
#include <doctest/doctest.h>

#include "flat_muscles.hpp"
#include "core/error.hpp"
#include "muscles/attached_muscle_force.hpp"
#include "muscles/muscle_force.hpp"
#include "muscles/skin_geometry.hpp"

#include <Eigen/Geometry>

using namespace mimik;

namespace {

// a flat sheet of skin at z = 0, 1 mm grid over [x0, x1] x [y0, y1], normals +z
HeadModel sheet(int x0, int x1, int y0, int y1) {
    HeadModel h;
    const int nx = x1 - x0 + 1, ny = y1 - y0 + 1;
    h.V.resize(nx * ny, 3);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) h.V.row(i * ny + j) << x0 + i, y0 + j, 0.0;
    h.F.resize(2 * (nx - 1) * (ny - 1), 3);
    int f = 0;
    for (int i = 0; i + 1 < nx; ++i)
        for (int j = 0; j + 1 < ny; ++j) {
            const int a = i * ny + j, b = (i + 1) * ny + j, c = (i + 1) * ny + j + 1, d = i * ny + j + 1;
            h.F.row(f++) << a, b, c;
            h.F.row(f++) << a, c, d;
        }
    h.rigid.assign(static_cast<std::size_t>(h.V.rows()), 0);
    return h;
}

std::vector<int> loaded(const Eigen::MatrixXd& f) {
    std::vector<int> out;
    for (Eigen::Index i = 0; i < f.rows(); ++i)
        if (f.row(i).norm() > 0) out.push_back(static_cast<int>(i));
    return out;
}

}  // namespace

TEST_CASE("attached linear muscle: muscle_force at rest; slid or turned skin keeps its pull") {
    HeadModel h = sheet(-5, 40, -12, 12);
    h.rigid[10] = 1;
    const PlacedMuscle m = flat_linear_muscle();
    const AttachedMuscleForce attached(h, m);
    const Eigen::MatrixXd f0 = muscle_force(h, m);
    CHECK((attached(h.V) - f0).cwiseAbs().maxCoeff() < 1e-15);
    CHECK(attached.rest_force() == f0);

    // The skin slides 6 mm toward the origin: the same nodes pull, each as much,
    // along the fibre from the moved insertion to the origin.
    Eigen::MatrixXd slid = h.V;
    slid.col(0).array() -= 6.0;
    const Eigen::MatrixXd f = attached(slid);
    CHECK(loaded(f) == loaded(f0));
    const Eigen::Vector3d fibre = (m.origin - (m.insertion - Eigen::Vector3d(6, 0, 0))).normalized();
    for (int i : loaded(f0)) {
        CHECK(f.row(i).norm() == doctest::Approx(f0.row(i).norm()).epsilon(1e-13));
        CHECK((f.row(i).transpose().normalized() - fibre).norm() < 1e-13);
    }
    CHECK(std::acos(fibre.dot((m.origin - m.insertion).normalized())) > 0.05);  // it did turn
    // Evaluated at the slid positions, the placement's region pulls other skin:
    // what the attached force avoids.
    HeadModel moved = h;
    moved.V = slid;
    CHECK(loaded(muscle_force(moved, m)) != loaded(f0));

    // The skin turned rigidly about the origin: the forces turn with it.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    Eigen::MatrixXd turned = h.V;
    for (Eigen::Index i = 0; i < turned.rows(); ++i)
        turned.row(i) = (R * (h.V.row(i).transpose() - m.origin) + m.origin).transpose();
    CHECK((attached(turned).transpose() - R * f0.transpose()).cwiseAbs().maxCoeff() < 1e-13);
    CHECK_THROWS_AS(attached(h.V.topRows(3)), Error);
}

TEST_CASE("attached ring: muscle_force at rest; on tilted skin its pulls lie in the new tangent plane") {
    HeadModel h = sheet(-22, 22, -12, 12);
    const PlacedMuscle m = flat_ring();
    const AttachedMuscleForce attached(h, m);
    const Eigen::MatrixXd f0 = muscle_force(h, m);
    CHECK((attached(h.V) - f0).cwiseAbs().maxCoeff() < 1e-15);

    // The sheet drawn in toward the centre by 20 % and tilted by 15 degrees
    // about the u axis: every node pulls as hard as at rest, along the skin.
    const Eigen::Matrix3d R = Eigen::AngleAxisd(15 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
    Eigen::MatrixXd V = h.V;
    for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = (R * (0.8 * h.V.row(i).transpose())).transpose();
    const Eigen::MatrixXd f = attached(V);
    CHECK(loaded(f) == loaded(f0));
    const SkinGeometry g = skin_geometry(V, h.F);
    for (int i : loaded(f0)) {
        CHECK(f.row(i).norm() == doctest::Approx(f0.row(i).norm()).epsilon(1e-12));
        CHECK(std::abs(f.row(i).dot(g.normals.row(i))) < 1e-12 * f.row(i).norm());
        // toward the centre's side in both halves, as at rest
        CHECK(f.row(i).dot(-V.row(i)) > 0);
    }
}
