#include "core/error.hpp"
#include "surface/mesh_geometry.hpp"
#include "surface/range_grid.hpp"
#include "surface/regular_mesh.hpp"
#include "synthetic_range_image.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <limits>
#include <vector>

using namespace mimik;

TEST_SUITE("regular_mesh") {
    TEST_CASE("a face part of a sphere gives rows x columns nodes, two triangles per cell") {
        const RangeImage r = test::sphere_in_sphere();
        const SurfaceMesh m = regular_mesh(r, {});  // -100 .. 100 degrees
        // 61 rows (y = -60 .. 60 step 2); columns at -100, -98, ..., 100 degrees: 101.
        CHECK(r.rows == 61);
        CHECK(m.V.rows() == 61 * 101);
        CHECK(m.F.rows() == 2 * 60 * 100);
        CHECK(m.seam.empty());

        const UvQuality q = uv_triangle_quality(m.UV, m.F);
        CHECK(q.non_positive == 0);
        CHECK(q.min_angle_deg > 30);
        // Counter-clockwise seen from outside: every face normal points away from the centre.
        int inward = 0;
        for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
            const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
            if ((b - a).cross(c - a).dot((a + b + c) / 3) <= 0) ++inward;
        }
        CHECK(inward == 0);
        // Known node positions: on the skin sphere, (u, v) = (r_ref theta, y).
        CHECK(m.r_ref == doctest::Approx(test::ray_radius(90, 30)));  // median skin radius over |y| <= 60
        double worst = 0;
        for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
            worst = std::max(worst, std::abs(m.V.row(i).norm() - 90));
            const double theta = std::atan2(m.V(i, 0), m.V(i, 2));
            CHECK(m.UV(i, 0) == doctest::Approx(m.r_ref * theta));
            CHECK(m.UV(i, 1) == doctest::Approx(m.V(i, 1)));
            CHECK(m.ray(i, 0) == int(std::lround((m.V(i, 1) - r.y0) / r.dy)));
        }
        CHECK(worst < 1e-9);
    }

    TEST_CASE("the column angles wrap: an image starting at theta = 0 still gives the front part") {
        RangeImage r = test::sphere_in_sphere();
        // Rotate the columns so that column 0 is at theta = 0 (front).
        const int half = r.cols / 2;
        RangeImage s = r;
        s.theta0 = 0;
        for (int c = 0; c < r.cols; ++c) s.skin_radius.col(c) = r.skin_radius.col((c + half) % r.cols);
        const SurfaceMesh m = regular_mesh(s, {});
        CHECK(m.V.rows() == 61 * 101);
        CHECK(m.UV.col(0).minCoeff() == doctest::Approx(-m.r_ref * 100 * test::kPi / 180));
        CHECK(m.UV.col(0).maxCoeff() == doctest::Approx(m.r_ref * 100 * test::kPi / 180));
        CHECK(uv_triangle_quality(m.UV, m.F).non_positive == 0);
    }

    TEST_CASE("a missing ray makes a hole: one node and the eight triangles around it go") {
        RangeImage r = test::sphere_in_sphere();
        r.skin_radius(30, 90) = std::numeric_limits<double>::quiet_NaN();  // theta = 0, y = 0
        const SurfaceMesh m = regular_mesh(r, {});
        CHECK(m.V.rows() == 61 * 101 - 1);
        CHECK(m.F.rows() == 2 * 60 * 100 - 8);
        const auto boundary = boundary_vertices(int(m.V.rows()), m.F);
        int on = 0;
        for (auto b : boundary) on += b;
        CHECK(on == 2 * 61 + 2 * 99 + 8);  // outer rim + the hole's ring
    }

    TEST_CASE("two regions touching at one ray (a bow tie) are split; the larger piece is kept") {
        RangeImage r = test::sphere_in_sphere();
        const double nan = std::numeric_limits<double>::quiet_NaN();
        // Valid: lower-left block (rows <= 30, columns <= 100) and upper-right block
        // (rows >= 30, columns >= 100); they share only the ray (30, 100).
        for (int i = 0; i < r.rows; ++i)
            for (int c = 0; c < r.cols; ++c)
                if (!((i <= 30 && c <= 100) || (i >= 30 && c >= 100))) r.skin_radius(i, c) = nan;
        const SurfaceMesh m = regular_mesh(r, {});
        // Columns 40 .. 100 (-100 .. 20 degrees) x rows 0 .. 30 beat 100 .. 140 x 30 .. 60.
        CHECK(m.V.rows() == 31 * 61);
        CHECK(m.F.rows() == 2 * 30 * 60);
        CHECK(m.UV.col(1).maxCoeff() == doctest::Approx(0.0));
        CHECK(uv_triangle_quality(m.UV, m.F).non_positive == 0);
    }

    TEST_CASE("full circle: column 0 is duplicated at +2 pi and the seam pairs are listed") {
        const RangeImage r = test::sphere_in_sphere();
        RegularMeshOptions o;
        o.theta_min_deg = -180;
        o.theta_max_deg = 180;
        const SurfaceMesh m = regular_mesh(r, o);
        CHECK(m.V.rows() == 61 * 181);
        CHECK(m.F.rows() == 2 * 60 * 180);
        REQUIRE(m.seam.size() == 61);
        for (const auto& [a, b] : m.seam) {
            CHECK((m.V.row(a) - m.V.row(b)).norm() < 1e-9);
            CHECK(m.UV(b, 0) - m.UV(a, 0) == doctest::Approx(2 * test::kPi * m.r_ref));
            CHECK(m.UV(a, 1) == m.UV(b, 1));
            CHECK(m.ray(a, 1) == m.ray(b, 1));
        }
        CHECK(uv_triangle_quality(m.UV, m.F).non_positive == 0);
    }

    TEST_CASE("a malformed range image is an input error naming the field") {
        RangeImage r = test::sphere_in_sphere();
        r.bone_radius.resize(3, 3);
        try {
            regular_mesh(r, {});
            FAIL("no error");
        } catch (const Error& e) {
            CHECK(e.kind() == ErrorKind::Input);
            CHECK(std::string(e.what()).find("bone_radius") != std::string::npos);
        }
        RangeImage empty = test::sphere_in_sphere();
        empty.skin_radius.setConstant(std::numeric_limits<double>::quiet_NaN());
        CHECK_THROWS_AS(regular_mesh(empty, {}), Error);
    }
}

TEST_SUITE("neck border") {
    // Ragged lower ends below a chin landmark: column c's skin starts at row
    // bottom(c) (rows below are NaN).
    RangeImage ragged(bool full_circle, const std::vector<int>& bottom_of) {
        test::SphereSpec s;
        s.full_circle = full_circle;
        RangeImage r = test::sphere_in_sphere(s);
        r.landmarks["chin"] = Eigen::Vector3d(0, r.y0 + 20 * r.dy, 80);  // row 20
        for (int c = 0; c < r.cols; ++c)
            for (int row = 0; row < bottom_of[size_t(c) % bottom_of.size()]; ++row)
                r.skin_radius(row, c) = std::numeric_limits<double>::quiet_NaN();
        return r;
    }
    int lowest_kept(const RangeImage& r, const std::vector<uint8_t>& out, int c) {
        for (int row = 0; row < r.rows; ++row)
            if (skin_ray(r, out, row, c)) return row;
        return -1;
    }

    TEST_CASE("a neck whole all round is cut level at the lowest row where the tube is complete") {
        const std::vector<int> teeth = {2, 5, 3, 6, 1, 4};  // 180 columns, every one with skin below the chin
        const RangeImage r = ragged(true, teeth);
        std::vector<uint8_t> out(size_t(r.rows) * r.cols, 0);
        const int trimmed = trim_neck_border(r, out);
        int expect = 0;
        for (int c = 0; c < r.cols; ++c) {
            CHECK(lowest_kept(r, out, c) == 6);
            expect += 6 - teeth[size_t(c) % teeth.size()];
        }
        CHECK(trimmed == expect);
        // the face grid leaves the same rays out
        CHECK(face_grid(r, {}).neck_trimmed == expect);
    }

    TEST_CASE("an open neck's border is raised only to step by one row per column") {
        // A V notch 6 rows deep in an otherwise level border at row 8.
        std::vector<int> bottom(111, 8);
        bottom[50] = 2;
        bottom[51] = 4;
        bottom[52] = 7;
        const RangeImage r = ragged(false, bottom);
        std::vector<uint8_t> out(size_t(r.rows) * r.cols, 0);
        trim_neck_border(r, out);
        // the notch's columns rise to one row below their neighbours at most:
        // 2 -> 7 (next to 8), 4 -> 6 (two columns from an 8), 7 stays
        std::vector<int> expect = bottom;
        expect[50] = 7;
        expect[51] = 6;
        for (int c = 0; c < r.cols; ++c) {
            CAPTURE(c);
            CHECK(lowest_kept(r, out, c) == expect[size_t(c)]);
        }
        // Never above the chin, and nothing without a chin landmark.
        RangeImage high = ragged(false, std::vector<int>(111, 30));
        std::vector<uint8_t> none(size_t(high.rows) * high.cols, 0);
        CHECK(trim_neck_border(high, none) == 0);
        RangeImage no_chin = ragged(true, {2, 5, 3});
        no_chin.landmarks.clear();
        CHECK(trim_neck_border(no_chin, none) == 0);
    }
}

TEST_SUITE("crown border") {
    // A sphere whose column c has skin up to row top_of(c) - 1 (the rows
    // above are NaN, as where horizontal rays leave a crown).
    RangeImage ragged_top(bool full_circle, const std::vector<int>& top_of) {
        test::SphereSpec s;
        s.full_circle = full_circle;
        RangeImage r = test::sphere_in_sphere(s);
        for (int c = 0; c < r.cols; ++c)
            for (int row = top_of[size_t(c) % top_of.size()]; row < r.rows; ++row)
                r.skin_radius(row, c) = std::numeric_limits<double>::quiet_NaN();
        return r;
    }
    int highest_kept(const RangeImage& r, const std::vector<uint8_t>& out, int c) {
        for (int row = r.rows - 1; row >= 0; --row)
            if (skin_ray(r, out, row, c)) return row;
        return -1;
    }

    TEST_CASE("the skin ends at the highest row that every column meets") {
        const std::vector<int> tops = {55, 52, 58, 50, 57, 54};  // of 61 rows; row 49 is the highest complete one
        const RangeImage r = ragged_top(true, tops);
        std::vector<uint8_t> out(size_t(r.rows) * r.cols, 0);
        const int trimmed = trim_crown(r, out);
        int expect = 0;
        for (int c = 0; c < r.cols; ++c) {
            CAPTURE(c);
            CHECK(highest_kept(r, out, c) == 49);
            expect += tops[size_t(c) % tops.size()] - 50;
        }
        CHECK(trimmed == expect);
        CHECK(face_grid(r, {}).crown_trimmed == expect);
        // the face grid's cells then end at one row all round
        const FaceGrid g = face_grid(r, {});
        for (int j = 0; j + 1 < g.J(); ++j) {
            CHECK(g.has(48, j));
            CHECK_FALSE(g.has(49, j));
        }
        // A ray missing below that row (a hole in the scan) does not lower it.
        RangeImage holed = r;
        holed.skin_radius(30, 7) = std::numeric_limits<double>::quiet_NaN();
        std::vector<uint8_t> out2(size_t(r.rows) * r.cols, 0);
        CHECK(trim_crown(holed, out2) == expect);
    }

    TEST_CASE("no crown trim off a full circle, or without a complete row") {
        const RangeImage part = ragged_top(false, {55, 52, 58});
        std::vector<uint8_t> out(size_t(part.rows) * part.cols, 0);
        CHECK(trim_crown(part, out) == 0);
        RangeImage empty = test::sphere_in_sphere({});
        empty.skin_radius.col(3).setConstant(std::numeric_limits<double>::quiet_NaN());
        std::vector<uint8_t> none(size_t(empty.rows) * empty.cols, 0);
        CHECK(trim_crown(empty, none) == 0);
        CHECK(std::count(none.begin(), none.end(), uint8_t(1)) == 0);
    }
}
