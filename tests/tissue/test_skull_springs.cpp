#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_file.hpp"
#include "surface/mesh_geometry.hpp"
#include "surface/regular_mesh.hpp"
#include "synthetic_range_image.hpp"
#include "tissue/skull_anchors.hpp"
#include "tissue/tissue_path.hpp"
#include "tissue/tissue_springs.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

using namespace mimik;

TEST_SUITE("springs") {
    TEST_CASE("the elasticity table loads with a source per value") {
        const TissueElasticity t = load_tissue_elasticity();
        CHECK(t.modulus_kpa[size_t(Tissue::Skin)] == doctest::Approx(36.5));  // facial skin, Luboz et al. 2014
        CHECK(t.shear_to_young == doctest::Approx(1.0 / 3).epsilon(1e-3));      // incompressible tissue
        CHECK(t.modulus_kpa[size_t(Tissue::Fat)] == doctest::Approx(3.25));
        CHECK(t.modulus_kpa[size_t(Tissue::Muscle)] == doctest::Approx(7));
        CHECK(t.modulus_kpa[size_t(Tissue::Air)] == 0);
        CHECK(t.air_fraction_limit == doctest::Approx(0.5));
    }

    TEST_CASE("a bad elasticity table is an input error naming file, field and value") {
        const std::string path = std::string(MIMIK_TEST_OUTPUT_DIR) + "/bad_elasticity.json";
        std::string text(reinterpret_cast<const char*>(read_file(data_path("tissue_elasticity.json")).data()),
                         read_file(data_path("tissue_elasticity.json")).size());
        const auto at = text.find("\"modulus_kpa\": 3.25");
        REQUIRE(at != std::string::npos);
        text.replace(at, 19, "\"modulus_kpa\": -3.25");
        write_file_atomic(path, text);
        try {
            load_tissue_elasticity(path);
            FAIL("no error");
        } catch (const Error& e) {
            const std::string msg = e.what();
            CHECK(e.kind() == ErrorKind::Input);
            CHECK(msg.find("bad_elasticity.json") != std::string::npos);
            CHECK(msg.find("fat") != std::string::npos);
            CHECK(msg.find("-3.25") != std::string::npos);
        }
    }

    TEST_CASE("series formula of two layers") {
        TissueElasticity t;
        t.modulus_kpa[size_t(Tissue::Skin)] = 100;
        t.modulus_kpa[size_t(Tissue::Fat)] = 4;
        // 2 mm of skin and 6 mm of fat: 1/c = (1/8) (2/100 + 6/4) -> c = 8 / 1.52.
        const ColumnModulus c = series_modulus({{Tissue::Fat, 6}, {Tissue::Skin, 2}}, t);
        CHECK(c.modulus_kpa == doctest::Approx(8 / 1.52));
        CHECK(c.length_mm == doctest::Approx(8));
        // An air gap is left out of the column.
        const ColumnModulus g = series_modulus({{Tissue::Fat, 6}, {Tissue::Air, 3}, {Tissue::Skin, 2}}, t);
        CHECK(g.modulus_kpa == doctest::Approx(8 / 1.52));
        CHECK(g.air_mm == doctest::Approx(3));
    }

    TEST_CASE("the lips' cut decides between the jaws where the labels come from a region map") {
        // The region map's jaws meet level at y = -30 (row 15, the mouth corners'
        // height); the contact line bows down to y = -36 (row 12) between
        // columns 50 and 60, a row per column at most.
        RangeImage r = test::sphere_in_sphere();
        const auto row_of = [&](double y) { return int(std::lround((y - r.y0) / r.dy)); };
        for (int i = 0; i < r.rows; ++i)
            if (r.y0 + i * r.dy < -30) r.bone_label.row(i).setConstant(2);
        r.landmarks["subnasale"] = Eigen::Vector3d(0, -16, 80);
        r.landmarks["lip_lower"] = Eigen::Vector3d(0, -44, 80);
        GridCut cut;
        cut.name = "mouth";
        cut.first_col = 50;
        cut.rows = {15, 14, 13, 12, 12, 12, 12, 12, 13, 14, 15};
        REQUIRE(row_of(-30) == 15);
        RegularMeshOptions ro;
        ro.cuts = {cut};
        const SurfaceMesh mesh = regular_mesh(r, ro);
        REQUIRE(mesh.cuts.size() == 1);
        // A CT's labels (no region map) are kept: the upper lip's edge stays on the mandible.
        const SkullAnchors ct = skull_anchors(mesh, r, &cut);
        r.region = Eigen::MatrixXi::Zero(r.rows, r.cols);
        const SkullAnchors scan = skull_anchors(mesh, r, &cut);
        int moved_up = 0, kept_ct = 0;
        for (int i = 0; i < int(mesh.V.rows()); ++i) {
            const int row = mesh.ray(i, 0), col = mesh.ray(i, 1);
            const bool in_cut = col >= 50 && col <= 60;
            const int cut_row = in_cut ? cut.rows[size_t(col - 50)] : -1;
            if (in_cut && row > cut_row && row < 15) {
                CHECK(scan.bone(i) == 1);  // above the cut: the maxilla's
                moved_up += ct.bone(i) == 2;
            } else if (!(in_cut && row == cut_row)) {
                CHECK(scan.bone(i) == ct.bone(i));  // elsewhere nothing changes
                ++kept_ct;
            }
        }
        CHECK(moved_up > 0);
        CHECK(kept_ct > 0);
        for (const auto& [upper, lower] : mesh.cuts[0].pairs) {
            CHECK(scan.bone(upper) == 1);
            CHECK(scan.bone(lower) == 2);
            CHECK(ct.bone(upper) == ct.bone(lower));
        }
    }

    TEST_CASE("sphere in sphere: anchors on the bone sphere, springs by the series formula") {
        RangeImage r = test::sphere_in_sphere();
        for (int i = 0; i < r.rows; ++i)
            if (r.y0 + i * r.dy < -30) r.bone_label.row(i).setConstant(2);
        const SurfaceMesh mesh = regular_mesh(r, {});
        const SkullAnchors a = skull_anchors(mesh, r);
        const int nv = int(mesh.V.rows());
        for (int i = 0; i < nv; ++i) {
            CHECK(a.skull.row(i).norm() == doctest::Approx(80));
            // Along the node's own horizontal ray: same height and angle.
            CHECK(a.skull(i, 1) == doctest::Approx(mesh.V(i, 1)));
            CHECK(std::atan2(a.skull(i, 0), a.skull(i, 2)) == doctest::Approx(std::atan2(mesh.V(i, 0), mesh.V(i, 2))));
            CHECK(a.bone(i) == (mesh.V(i, 1) < -30 ? 2 : 1));
        }

        const TissueElasticity table = load_tissue_elasticity();
        SpringReport rep;
        const std::vector<Spring> springs = tissue_springs(mesh, r, a, table, {}, &rep);
        CHECK(rep.main_springs == nv);
        CHECK(rep.no_bone == 0);
        CHECK(rep.air_struts == 0);
        const Eigen::VectorXd area = vertex_areas(mesh.V, mesh.F);
        const double e_skin = 36.5, e_fat = 3.25;
        std::vector<double> k_main(size_t(nv), 0), shear(size_t(nv), 0);
        std::vector<int> n_struts(size_t(nv), 0);
        for (const Spring& s : springs) {
            if (s.strut) {
                ++n_struts[size_t(s.node)];
            } else {
                k_main[size_t(s.node)] = s.stiffness;
                shear[size_t(s.node)] = s.shear;
                CHECK((s.anchor - a.skull.row(s.node).transpose()).norm() < 1e-12);
            }
        }
        const auto adj = vertex_adjacency(nv, mesh.F);
        double worst = 0;
        for (int i = 0; i < nv; ++i) {
            const double y = mesh.V(i, 1);
            const double l_skin = test::ray_radius(90, y) - test::ray_radius(86, y);
            const double l_fat = test::ray_radius(86, y) - test::ray_radius(80, y);
            const double l = l_skin + l_fat;
            const double c_kpa = l / (l_skin / e_skin + l_fat / e_fat);
            const double k = c_kpa * 1e-3 * area(i) / l;  // the whole column, N/mm
            REQUIRE(n_struts[size_t(i)] == int(adj[size_t(i)].size()));
            // The main spring is one of the 1 + n springs sharing the node's area.
            const double expect = k / (1 + n_struts[size_t(i)]);
            worst = std::max(worst, std::abs(k_main[size_t(i)] - expect) / expect);
            // The column's shear G A / l = k / 3 (incompressible) rides on the main spring.
            CHECK(shear[size_t(i)] == doctest::Approx(k / 3).epsilon(1e-3));
        }
        MESSAGE("largest relative deviation of a main spring from the series formula: " << worst);
        CHECK(worst < 1e-12);
        // One figure worked out by hand, against the code's own output: at the
        // equator the column is 4 mm of skin (36.5 kPa) over 6 mm of fat
        // (3.25 kPa), l = 10 mm, so c = 10 / (4/36.5 + 6/3.25) = 5.1132 kPa, and
        // the main spring is c * 1e-3 * area / l shared by its 1 + n springs.
        int eq = 0;
        for (int i = 1; i < nv; ++i)
            if (std::abs(mesh.V(i, 1)) < std::abs(mesh.V(eq, 1))) eq = i;
        REQUIRE(std::abs(mesh.V(eq, 1)) < 1.0);  // within 1 mm of the equator: l = 10 mm to 1e-4
        CHECK(table.modulus_kpa[size_t(Tissue::Skin)] == 36.5);
        CHECK(table.modulus_kpa[size_t(Tissue::Fat)] == 3.25);
        CHECK(k_main[size_t(eq)] * (1 + n_struts[size_t(eq)]) * 10.0 / (1e-3 * area(eq)) ==
              doctest::Approx(5.1132).epsilon(2e-4));
    }

    TEST_CASE("struts by the series formula over the layers they cross: layered sphere in sphere, closed form") {
        // Three concentric shells around a bone sphere, centred on the scan's
        // axis and scanned by horizontal rays: skin 90 -> 87.5 mm, fat -> 83 mm,
        // muscle -> 78 mm (bone). A strut runs straight from a skin node to a
        // neighbour's bone point; the length it runs inside each shell follows
        // from where the line meets the spheres (a quadratic in the line's
        // parameter), which gives its compliance sum_h l_h / E_h in closed form.
        const double radius[4] = {78, 83, 87.5, 90};  // bone, muscle|fat, fat|skin, skin (mm)
        const TissueElasticity table = load_tissue_elasticity();
        const double e[3] = {table.modulus_kpa[size_t(Tissue::Muscle)], table.modulus_kpa[size_t(Tissue::Fat)],
                             table.modulus_kpa[size_t(Tissue::Skin)]};
        test::SphereSpec spec;
        spec.dy = 1;
        spec.dtheta_deg = 1;
        spec.y_min = -50;
        spec.y_max = 50;
        RangeImage r = test::sphere_in_sphere(spec);
        for (int i = 0; i < r.rows; ++i) {
            const double y = r.y0 + i * r.dy;
            double rr[4];
            for (int k = 0; k < 4; ++k) rr[k] = test::ray_radius(radius[k], y);
            for (int j = 0; j < r.cols; ++j) {
                r.skin_radius(i, j) = rr[3];
                r.bone_radius(i, j) = rr[0];
                r.layers[size_t(i) * r.cols + j] = {
                    {Tissue::Muscle, rr[1] - rr[0]}, {Tissue::Fat, rr[2] - rr[1]}, {Tissue::Skin, rr[3] - rr[2]}};
            }
        }
        RegularMeshOptions mo;
        mo.theta_min_deg = -40;
        mo.theta_max_deg = 40;
        const SurfaceMesh mesh = regular_mesh(r, mo);
        const SkullAnchors a = skull_anchors(mesh, r);
        SpringReport rep;
        const std::vector<Spring> springs = tissue_springs(mesh, r, a, table, {}, &rep);
        const Eigen::VectorXd area = vertex_areas(mesh.V, mesh.F);
        const auto adj = vertex_adjacency(int(mesh.V.rows()), mesh.F);

        // The closed form: the part of the segment X + t (P - X), t in [0, 1],
        // inside the sphere of radius R (|X + t d|^2 < R^2 between the roots).
        auto inside = [](const Eigen::Vector3d& x, const Eigen::Vector3d& d, double R) {
            const double qa = d.squaredNorm(), qb = 2 * x.dot(d), qc = x.squaredNorm() - R * R;
            const double disc = qb * qb - 4 * qa * qc;
            if (disc <= 0) return 0.0;
            const double t1 = (-qb - std::sqrt(disc)) / (2 * qa), t2 = (-qb + std::sqrt(disc)) / (2 * qa);
            return std::max(0.0, std::min(1.0, t2) - std::max(0.0, t1));
        };
        double worst = 0, radial = 0, radial_exact = 0, length_sum = 0;
        long checked = 0;
        for (const Spring& s : springs) {
            if (!s.strut) continue;
            const int i = s.node;
            const Eigen::Vector3d x = mesh.V.row(i).transpose(), d = s.anchor - x;
            const double len = d.norm();
            double compliance = 0, bone = 0;
            double below = inside(x, d, radius[0]);
            bone = below * len;
            for (int h = 0; h < 3; ++h) {
                const double part = inside(x, d, radius[h + 1]) - inside(x, d, radius[h]);
                compliance += part * len / e[h];
            }
            compliance += bone / table.modulus_kpa[size_t(Tissue::Bone)];
            REQUIRE(inside(x, d, radius[3]) == doctest::Approx(1.0));  // no air: the chord stays in the skin
            const int n = 1 + int(adj[size_t(i)].size());
            const double k = 1e-3 * area(i) / n / compliance;
            worst = std::max(worst, std::abs(s.stiffness - k) / k);
            const Eigen::Vector3d radial_dir = x.normalized();
            const double c2 = std::pow(d.normalized().dot(radial_dir), 2);
            radial += s.stiffness * c2;
            radial_exact += k * c2;
            length_sum += len;
            ++checked;
        }
        REQUIRE(checked == rep.struts);
        REQUIRE(checked > 1000);
        MESSAGE(checked << " struts, mean length " << length_sum / checked << " mm (tissue 12 mm deep); largest relative deviation from the closed form "
                        << worst << "; radial stiffness of all struts " << radial << " N/mm vs " << radial_exact
                        << " closed form");
        // The shells' radii are interpolated linearly between the rows (1 mm apart):
        // the interfaces a strut crosses are off by the chord's sag, ~1e-5 of the lengths.
        CHECK(worst < 1e-4);
        CHECK(radial == doctest::Approx(radial_exact).epsilon(1e-5));
    }

    TEST_CASE("scan mode: the database modulus replaces the layers, along every strut too") {
        RangeImage r = test::sphere_in_sphere();
        r.layers.clear();
        r.modulus_kpa = Eigen::MatrixXd::Constant(r.rows, r.cols, 20.0);
        const SurfaceMesh mesh = regular_mesh(r, {});
        const SkullAnchors a = skull_anchors(mesh, r);
        SpringOptions so;
        so.struts = false;
        const std::vector<Spring> springs = tissue_springs(mesh, r, a, load_tissue_elasticity(), so);
        const Eigen::VectorXd area = vertex_areas(mesh.V, mesh.F);
        REQUIRE(springs.size() == size_t(mesh.V.rows()));
        for (const Spring& s : springs) {
            const double l = test::ray_radius(90, mesh.V(s.node, 1)) - test::ray_radius(80, mesh.V(s.node, 1));
            CHECK(s.stiffness == doctest::Approx(20 * 1e-3 * area(s.node) / l));
            CHECK_FALSE(s.strut);
        }
        // With struts: one modulus everywhere between bone and skin, so every
        // spring is 20 kPa over its own length with its share of the area.
        const std::vector<Spring> all = tissue_springs(mesh, r, a, load_tissue_elasticity(), {});
        const auto adj = vertex_adjacency(int(mesh.V.rows()), mesh.F);
        double worst = 0;
        for (const Spring& s : all) {
            const double len = (mesh.V.row(s.node).transpose() - s.anchor).norm();
            const double k = 20 * 1e-3 * area(s.node) / double(1 + adj[size_t(s.node)].size()) / len;
            worst = std::max(worst, std::abs(s.stiffness - k) / k);
        }
        MESSAGE("uniform column, largest relative deviation of a spring from 20 kPa * share / length: " << worst);
        CHECK(worst < 1e-9);
    }

    TEST_CASE("a path's tissue: air outside the skin, the layers along a ray, bone below") {
        const RangeImage r = test::sphere_in_sphere();
        const TissueElasticity table = load_tissue_elasticity();
        const TissuePaths paths(r, table);
        // Along the equator's ray at theta = 0.3 rad, from 100 mm (air) to 70 mm (bone):
        // 10 mm air, 4 mm skin, 6 mm fat, 10 mm bone.
        const Eigen::Vector3d dir(std::sin(0.3), 0, std::cos(0.3));
        const PathSeries p = paths.along(100 * dir, 70 * dir);
        CHECK(p.air_mm == doctest::Approx(10).epsilon(1e-8));
        CHECK(p.tissue_mm == doctest::Approx(20).epsilon(1e-8));
        const double c = 4 / 36.5 + 6 / 3.25 + 10 / table.modulus_kpa[size_t(Tissue::Bone)];
        CHECK(p.compliance_mm_per_kpa == doctest::Approx(c).epsilon(1e-8));
        CHECK(paths.modulus_at(95 * dir) == 0);
        CHECK(paths.modulus_at(88 * dir) == 36.5);
        CHECK(paths.modulus_at(83 * dir) == 3.25);
        // A chord that stays outside the skin is all air.
        const PathSeries out = paths.along(Eigen::Vector3d(-50, 0, 95), Eigen::Vector3d(50, 0, 95));
        CHECK(out.tissue_mm == 0);
        CHECK(out.air_mm == doctest::Approx(100));
    }

    TEST_CASE("a strut whose path is mostly air is not made; the springs that are share the node's area") {
        const RangeImage r = test::sphere_in_sphere();
        const SurfaceMesh mesh = regular_mesh(r, {});
        SkullAnchors a = skull_anchors(mesh, r);
        const auto adj = vertex_adjacency(int(mesh.V.rows()), mesh.F);
        // Move one node's bone point far outside the head: every strut toward it
        // runs mostly through air.
        int j = 0;
        for (int i = 1; i < mesh.V.rows(); ++i)
            if (std::abs(mesh.V(i, 1)) < std::abs(mesh.V(j, 1))) j = i;
        a.skull.row(j) = 3 * mesh.V.row(j);
        SpringReport rep;
        const std::vector<Spring> springs = tissue_springs(mesh, r, a, load_tissue_elasticity(), {}, &rep);
        CHECK(rep.air_struts == int(adj[size_t(j)].size()));
        const Eigen::VectorXd area = vertex_areas(mesh.V, mesh.F);
        for (int i : adj[size_t(j)]) {
            int n = 0;
            double k_main = 0;
            for (const Spring& s : springs)
                if (s.node == i) {
                    ++n;
                    CHECK((s.anchor - a.skull.row(j).transpose()).norm() > 1e-9);  // no strut toward j
                    if (!s.strut) k_main = s.stiffness;
                }
            CHECK(n == int(adj[size_t(i)].size()));  // the main spring and the other n - 1 struts
            const double l = test::ray_radius(90, mesh.V(i, 1)) - test::ray_radius(80, mesh.V(i, 1));
            const double ls = test::ray_radius(90, mesh.V(i, 1)) - test::ray_radius(86, mesh.V(i, 1));
            const double c = l / (ls / 36.5 + (l - ls) / 3.25);
            CHECK(k_main == doctest::Approx(c * 1e-3 * area(i) / l / n));
        }
    }

    TEST_CASE("no bone under a node: no spring; a column of air: no spring") {
        RangeImage r = test::sphere_in_sphere();
        r.bone_radius(30, 90) = std::numeric_limits<double>::quiet_NaN();
        r.layers[size_t(30) * r.cols + 80] = {{Tissue::Air, 8}, {Tissue::Skin, 2}};
        const SurfaceMesh mesh = regular_mesh(r, {});
        const SkullAnchors a = skull_anchors(mesh, r);
        SpringReport rep;
        tissue_springs(mesh, r, a, load_tissue_elasticity(), {}, &rep);
        CHECK(rep.no_bone == 1);
        CHECK(rep.air_columns == 1);
        CHECK(rep.main_springs == int(mesh.V.rows()) - 2);
    }
}
