// Unit tests of the range-scan-only mode on small files and analytic shapes.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "acquire/scan/clean_scan.hpp"
#include "acquire/scan/face_regions.hpp"
#include "acquire/scan/mesh_ray_caster.hpp"
#include "acquire/scan/orient_scan.hpp"
#include "acquire/scan/read_mesh_file.hpp"
#include "acquire/scan/scan.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "scan_test_util.hpp"

#include <cmath>

using namespace mimik;
using namespace mimik::test;

namespace {

std::string path(const std::string& name) { return temp_dir() + "/" + name; }

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

// Landmarks on a sphere of radius R about the origin, face toward +z.
Landmarks sphere_landmarks(double R) {
    auto on = [&](double deg_lat, double deg_lon) {
        const double a = deg_lat * M_PI / 180, b = deg_lon * M_PI / 180;
        return Eigen::Vector3d(R * std::cos(a) * std::sin(b), R * std::sin(a), R * std::cos(a) * std::cos(b));
    };
    Landmarks lm;
    lm["nose_tip"] = on(0, 0);
    lm["eye_outer_l"] = on(20, 30);
    lm["eye_outer_r"] = on(20, -30);
    lm["eye_center_l"] = on(20, 17);
    lm["eye_center_r"] = on(20, -17);
    lm["eye_inner_l"] = on(20, 6);
    lm["eye_inner_r"] = on(20, -6);
    lm["mouth_corner_l"] = on(-20, 14);
    lm["mouth_corner_r"] = on(-20, -14);
    lm["chin"] = on(-40, 0);
    return lm;
}

std::string write_db(const std::string& name, const std::string& regions) {
    const std::string p = path(name);
    write_file_atomic(p, "{\"format\": \"mimik-stiffness-database\", \"version\": 1, \"regions\": " + regions + "}");
    return p;
}

}  // namespace

TEST_CASE("scan.obj: polygons, negative indices, texture coordinates") {
    write_file_atomic(path("quad.obj"),
                      "# test\nmtllib none.mtl\nv 0 0 0\nv 2 0 0\nv 2 3 0\nv 0 3 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                      "f -4/-4 -3/-3 -2/-2 -1/-1\n");
    std::string format;
    const ScanMesh m = read_obj(path("quad.obj"), &format);
    CHECK(format == "obj");
    REQUIRE(m.V.rows() == 4);
    REQUIRE(m.F.rows() == 2);
    CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
    CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 3));
    CHECK(m.V(2, 1) == 3.0);
    REQUIRE(m.FTC.rows() == 2);
    CHECK(m.TC(m.FTC(1, 1), 0) == 1.0);
    write_file_atomic(path("bad.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
    const std::string e = error_of([] { read_obj(path("bad.obj")); });
    CHECK(e.find("bad.obj") != std::string::npos);
    CHECK(e.find("line 4") != std::string::npos);
    CHECK(e.find("(got 9)") != std::string::npos);
}

TEST_CASE("scan.ply: ascii, binary little and big endian give the same mesh") {
    const ScanMesh s = sphere_mesh(Eigen::Vector3d(1, 2, 3), 10, 8, 12);
    for (const std::string fmt : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        write_ply(path("s.ply"), s, fmt);
        std::string format;
        const ScanMesh m = read_mesh_file(path("s.ply"), &format);
        CAPTURE(fmt);
        REQUIRE(m.V.rows() == s.V.rows());
        REQUIRE(m.F.rows() == s.F.rows());
        CHECK((m.V - s.V).cwiseAbs().maxCoeff() < 1e-5);
        CHECK(m.F == s.F);
    }
    // Truncated binary body: an error naming the element.
    write_ply(path("t.ply"), s, "binary_little_endian");
    std::vector<uint8_t> bytes = read_file(path("t.ply"));
    bytes.resize(bytes.size() - 7);
    write_file_atomic(path("t.ply"), bytes);
    const std::string e = error_of([] { read_ply(path("t.ply")); });
    CHECK(e.find("t.ply") != std::string::npos);
    CHECK(e.find("element face") != std::string::npos);
    CHECK(e.find("truncated") != std::string::npos);
    // A hostile vertex count in a tiny file: an error, not an allocation.
    write_file_atomic(path("h.ply"), "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
    CHECK(error_of([] { read_ply(path("h.ply")); }).find("truncated") != std::string::npos);
}

TEST_CASE("scan.stl: binary and ascii, corners welded") {
    const ScanMesh s = sphere_mesh(Eigen::Vector3d::Zero(), 5, 6, 8);
    for (bool binary : {true, false}) {
        write_stl(path("s.stl"), s, binary);
        std::string format;
        const ScanMesh m = read_mesh_file(path("s.stl"), &format);
        CHECK(format == (binary ? "stl-binary" : "stl-ascii"));
        CHECK(m.V.rows() == s.V.rows());  // welded back to shared vertices
        CHECK(m.F.rows() == s.F.rows());
    }
    // Binary with trailing bytes after the facets (some exporters pad).
    write_stl(path("p.stl"), s, true);
    std::vector<uint8_t> bytes = read_file(path("p.stl"));
    bytes.resize(bytes.size() + 16, 0);
    write_file_atomic(path("p.stl"), bytes);
    CHECK(read_stl(path("p.stl")).F.rows() == s.F.rows());
}

TEST_CASE("scan.gltf: GLB through tinygltf") {
    const ScanMesh s = sphere_mesh(Eigen::Vector3d(0, 1, 0), 3, 6, 10);
    write_glb(path("s.glb"), s);
    std::string format;
    const ScanMesh m = read_mesh_file(path("s.glb"), &format);
    CHECK(format == "glb");
    REQUIRE(m.V.rows() == s.V.rows());
    CHECK((m.V - s.V).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(m.F == s.F);
}

TEST_CASE("scan.cleanup: counts of what is removed") {
    ScanMesh m = merge(sphere_mesh(Eigen::Vector3d::Zero(), 100, 20, 40), sphere_mesh(Eigen::Vector3d(30, 0, 60), 10, 6, 8));
    const long big_faces = 2 * 40 + 2 * 18 * 40, small_faces = 2 * 8 + 2 * 4 * 8;
    REQUIRE(m.F.rows() == big_faces + small_faces);
    // A duplicate vertex (copy of vertex 5), a degenerate face, a duplicate face and a fin on an edge.
    const long nv = m.V.rows();
    m.V.conservativeResize(nv + 2, 3);
    m.V.row(nv) = m.V.row(5);
    m.V.row(nv + 1) = 0.5 * (m.V.row(m.F(1, 0)) + m.V.row(m.F(1, 1))) + Eigen::RowVector3d(0.2, 0.3, 0.1);
    m.F.conservativeResize(m.F.rows() + 3, 3);
    m.F.row(m.F.rows() - 3) << 5, int(nv), 7;         // degenerate after welding
    m.F.row(m.F.rows() - 2) = m.F.row(0);             // duplicate
    m.F.row(m.F.rows() - 1) << m.F(1, 0), m.F(1, 1), int(nv) + 1;  // third face on an edge
    std::vector<std::string> removed;
    clean_scan(m, 0.05, &removed);
    auto has = [&](const std::string& s) {
        for (const auto& r : removed)
            if (r == s) return true;
        return false;
    };
    CHECK(has("merged duplicate vertices: 1"));
    CHECK(has("degenerate faces: 1"));
    CHECK(has("duplicate faces: 1"));
    CHECK(has("faces on non-manifold edges: 1"));
    CHECK(has("small components (eyes, teeth, hair bits, noise): 1 with " + std::to_string(small_faces) + " faces, 0.9% of the area"));  // polyhedral areas: (10/100)^2 of the spheres, a little less
    CHECK(m.F.rows() == big_faces);
    CHECK(m.V.rows() == 2 + 19 * 40);
}

// Character-tool heads weld their eyelash, tear-film and lid-occlusion sheets
// onto the skin along the lid margin: they share the margin's vertices (as
// separate copies, welded by the cleanup) and its edges, so a part found
// through shared corners would hold them. Parts join across manifold edges only.
TEST_CASE("scan.cleanup: a sheet welded on along a seam is a part of its own") {
    const int rings = 20, segments = 40;
    ScanMesh skin = sphere_mesh(Eigen::Vector3d::Zero(), 100, rings, segments);
    const long skin_faces = skin.F.rows();
    auto ring_vertex = [&](int i, int j) { return 2 + (i - 1) * segments + ((j % segments) + segments) % segments; };
    // A "lash" strip: 8 quads standing out of ring 10 over segments 0..8, its
    // root row copies of the ring's vertices (the skin's edges between them
    // become edges of three faces), its free row 12 mm outside.
    ScanMesh lash;
    lash.V.resize(18, 3);
    for (int j = 0; j <= 8; ++j) {
        const Eigen::Vector3d p = skin.V.row(ring_vertex(10, j)).transpose();
        lash.V.row(j) = p.transpose();
        lash.V.row(9 + j) = (p * 1.12 + Eigen::Vector3d(0, 3, 0)).transpose();
    }
    lash.F.resize(16, 3);
    for (int j = 0; j < 8; ++j) {
        lash.F.row(2 * j) << j, j + 1, 9 + j;
        lash.F.row(2 * j + 1) << j + 1, 10 + j, 9 + j;
    }
    // A flap touching the skin at one corner (a copy of a vertex of ring 5):
    // the skin has a seam (the lash's), so the flap is a part of its own too.
    ScanMesh flap;
    flap.V.resize(3, 3);
    const Eigen::Vector3d q = skin.V.row(ring_vertex(5, 20)).transpose();
    flap.V << q.transpose(), (q * 1.1).transpose(), (q * 1.1 + Eigen::Vector3d(0, 8, 0)).transpose();
    flap.F.resize(1, 3);
    flap.F << 0, 1, 2;
    ScanMesh m = merge(merge(skin, lash), flap);
    std::vector<std::string> removed;
    clean_scan(m, 0.05, &removed);
    std::string all;
    for (const auto& r : removed) all += r + "\n";
    INFO(all);
    // The strip's 8 root faces stand on skin edges, each then used three times:
    // dropped as the third face; the strip's other 8 faces touch the skin at
    // the seam's corners only (one part, joined at their free corners) and are
    // removed, with the flap. Joined through corners, they would have stayed.
    CHECK(all.find("merged duplicate vertices: 10\n") != std::string::npos);
    CHECK(all.find("faces on non-manifold edges: 8\n") != std::string::npos);
    CHECK(all.find("small components (eyes, teeth, hair bits, noise): 2 with 9 faces") != std::string::npos);
    CHECK(m.F.rows() == skin_faces);
    CHECK(m.V.rows() == skin.V.rows());
    CHECK((m.V.rowwise().norm().array() - 100).abs().maxCoeff() < 1e-9);  // only the sphere is left
    // Without the lash (no seam anywhere), the flap's corner joins it to the
    // skin: a scan's fold stays.
    ScanMesh folded = merge(skin, flap);
    clean_scan(folded, 0.05, nullptr);
    CHECK(folded.F.rows() == skin_faces + 1);
}

TEST_CASE("scan.landmarks: LJSON label masks, CSV, named JSON") {
    // Labels in a non-standard order: the masks, not the order, say which is which.
    std::string pts;
    for (int i = 0; i < 68; ++i) pts += (i ? "," : "") + std::string("[") + std::to_string(i) + ", " + std::to_string(2 * i) + ", 0]";
    auto mask = [](int a, int n) {
        std::string s;
        for (int i = a; i < a + n; ++i) s += (i > a ? "," : "") + std::to_string(i);
        return "[" + s + "]";
    };
    // File order: mouth first (0-19), then jaw (20-36), eyes, brows, nose.
    const std::string ljson = "{\"version\": 3, \"groups\": {\"LJSON\": {\"landmarks\": {\"points\": [" + pts +
                              "]}, \"labels\": [{\"label\": \"mouth\", \"mask\": " + mask(0, 20) + "}, {\"label\": \"jaw\", \"mask\": " +
                              mask(20, 17) + "}, {\"label\": \"left_eye\", \"mask\": " + mask(37, 6) + "}, {\"label\": \"right_eye\", \"mask\": " +
                              mask(43, 6) + "}, {\"label\": \"left_eyebrow\", \"mask\": " + mask(49, 5) +
                              "}, {\"label\": \"right_eyebrow\", \"mask\": " + mask(54, 5) + "}, {\"label\": \"nose\", \"mask\": " + mask(59, 9) + "}]}}}";
    write_file_atomic(path("l.ljson"), ljson);
    const Landmarks lm = load_landmarks(path("l.ljson"));
    CHECK(lm.at("ibug_48").x() == 0);   // first mouth point
    CHECK(lm.at("ibug_00").x() == 20);  // first jaw point
    CHECK(lm.at("ibug_30").x() == 62);  // nose tip: 4th nose point
    CHECK(lm.at("nose_tip").x() == 62);
    CHECK(lm.at("chin").x() == 28);           // jaw point 8
    CHECK(lm.at("eye_outer_r").x() == 37);    // iBUG 36 (image left = subject's right)
    CHECK(lm.at("eye_outer_l").x() == 46);    // iBUG 45
    CHECK(lm.at("mouth_corner_l").x() == 6);  // iBUG 54
    CHECK(lm.at("eye_center_l").x() == doctest::Approx((43 + 44 + 45 + 46 + 47 + 48) / 6.0));
    // Bad mask value: named.
    write_file_atomic(path("bad.ljson"), "{\"version\": 3, \"groups\": {\"g\": {\"landmarks\": {\"points\": [[0,0,0]]}, \"labels\": [{\"label\": \"nose\", \"mask\": [3]}]}}}");
    const std::string e = error_of([] { load_landmarks(path("bad.ljson")); });
    CHECK(e.find("groups.g.labels[0].mask[0]") != std::string::npos);
    CHECK(e.find("(got 3)") != std::string::npos);

    write_file_atomic(path("l.csv"), "name,x,y,z\nnose_tip,1,2,3\n30,4,5,6\n");
    const Landmarks c = load_landmarks(path("l.csv"));
    CHECK(c.at("nose_tip") == Eigen::Vector3d(1, 2, 3));
    CHECK(c.at("ibug_30") == Eigen::Vector3d(4, 5, 6));
    write_file_atomic(path("l.json"), "{\"landmarks\": {\"chin\": [0, -1, 2], \"nose_tip\": [0, 1, 3]}}");
    const Landmarks j = load_landmarks(path("l.json"));
    CHECK(j.at("chin") == Eigen::Vector3d(0, -1, 2));
    write_file_atomic(path("bad.json"), "{\"chin\": [0, \"x\", 2]}");
    CHECK(error_of([] { load_landmarks(path("bad.json")); }).find("chin") != std::string::npos);
}

TEST_CASE("scan.raycast: farthest and nearest hits on a sphere are exact at vertices") {
    const double R = 50;
    const ScanMesh s = sphere_mesh(Eigen::Vector3d(10, 0, -5), R, 32, 64);
    const MeshRayCaster caster(s.V, s.F);
    // Through the centre toward a vertex: both hits at R from the centre.
    const Eigen::Vector3d c(10, 0, -5);
    for (long v = 2; v < s.V.rows(); v += 37) {
        const Eigen::Vector3d d = (s.V.row(v).transpose() - c).normalized();
        CHECK(caster.farthest_hit(c, d) == doctest::Approx(R).epsilon(1e-9));
        // From outside: the near side at distance 200 - R, the far side at 200 + R (within the chord).
        const Eigen::Vector3d o = c - 200 * d;
        CHECK(caster.nearest_hit(o, d) == doctest::Approx(200 - R).epsilon(1e-3));
        CHECK(caster.farthest_hit(o, d) == doctest::Approx(200 + R).epsilon(1e-9));
    }
    CHECK(std::isnan(caster.farthest_hit(c + Eigen::Vector3d(0, 0, 500), Eigen::Vector3d(0, 0, 1))));
}

TEST_CASE("scan.range: sphere and cylinder give their analytic radii") {
    const double R = 100;
    ScanRangeOptions o;
    o.axis_x = 0;
    o.axis_z = 0;
    o.rows = 81;
    o.cols = 128;  // rays through the sphere's meridians (128 segments)
    const ScanMesh s = sphere_mesh(Eigen::Vector3d::Zero(), R, 90, 128);
    const RangeImage r = scan_mesh(s, sphere_landmarks(R), o, silent_progress());
    CHECK(r.cols == 128);
    CHECK(r.theta0 == doctest::Approx(-M_PI));
    double worst = 0;
    for (int i = 0; i < r.rows; ++i) {
        const double y = r.y0 + i * r.dy;
        if (std::fabs(y) > 0.9 * R) continue;
        for (int j = 0; j < r.cols; ++j) worst = std::max(worst, std::fabs(r.skin_radius(i, j) - std::sqrt(R * R - y * y)));
    }
    CHECK(worst < 0.35);  // chord error of 90 rings: R (1 - cos(pi / 180)) / cos(lat) ~ 0.02-0.3 mm
    // Automatic axis: the centre of the closed section.
    ScanRangeOptions a;
    a.rows = 41;
    const RangeImage ra = scan_mesh(s, sphere_landmarks(R), a, silent_progress());
    CHECK(std::hypot(ra.axis_x, ra.axis_z) < 3.0);

    const ScanMesh cyl = cylinder_mesh(5, -3, 80, -100, 100, 10, 96);
    ScanRangeOptions oc;
    oc.axis_x = 5;
    oc.axis_z = -3;
    oc.rows = 21;
    oc.cols = 96;
    Landmarks lm = sphere_landmarks(80);
    for (auto& kv : lm) kv.second += Eigen::Vector3d(5, 0, -3);
    const RangeImage rc = scan_mesh(cyl, lm, oc, silent_progress());
    for (int i = 1; i + 1 < rc.rows; ++i)
        for (int j = 0; j < rc.cols; ++j) CHECK(rc.skin_radius(i, j) == doctest::Approx(80).epsilon(1e-9));
}

TEST_CASE("scan.stiffness_db: the shipped database loads; bad files are named") {
    const StiffnessDatabase db = load_stiffness_database();
    for (const char* name : {"forehead", "brow", "eyelids", "nose", "cheeks", "upper_lip", "lower_lip", "chin", "jaw", "neck", "scalp"})
        CHECK(db.find(name) >= 0);
    CHECK(db.regions[size_t(db.find("jaw"))].mandible);
    CHECK_FALSE(db.regions[size_t(db.find("forehead"))].mandible);
    CHECK(db.regions[size_t(db.find("forehead"))].depth_mm < db.regions[size_t(db.find("cheeks"))].depth_mm);

    const std::string p1 = write_db("neg.json", "[{\"name\": \"a\", \"modulus_kpa\": 10, \"depth_mm\": -2, \"where\": {}}]");
    std::string e = error_of([&] { load_stiffness_database(p1); });
    CHECK(e.find("neg.json") != std::string::npos);
    CHECK(e.find("regions[0].depth_mm") != std::string::npos);
    CHECK(e.find("-2") != std::string::npos);
    const std::string p2 = write_db("lvl.json", "[{\"name\": \"a\", \"modulus_kpa\": 10, \"depth_mm\": 2, \"where\": {\"above\": {\"level\": \"knee\"}}}]");
    e = error_of([&] { load_stiffness_database(p2); });
    CHECK(e.find("regions[0].where.above.level") != std::string::npos);
    CHECK(e.find("knee") != std::string::npos);
    const std::string p3 = write_db("miss.json", "[{\"name\": \"a\", \"depth_mm\": 2, \"where\": {}}]");
    CHECK(error_of([&] { load_stiffness_database(p3); }).find("regions[0].modulus_kpa: required field is missing") != std::string::npos);
    const std::string p4 = write_db("dup.json", "[{\"name\": \"a\", \"modulus_kpa\": 1, \"depth_mm\": 2, \"where\": {}}, {\"name\": \"a\", \"modulus_kpa\": 1, \"depth_mm\": 2, \"where\": {}}]");
    CHECK(error_of([&] { load_stiffness_database(p4); }).find("regions[1].name: duplicate region name") != std::string::npos);
    const std::string p5 = write_db("key.json", "[{\"name\": \"a\", \"modulus_kpa\": 1, \"depth_mm\": 2, \"where\": {\"left\": 1}}]");
    CHECK(error_of([&] { load_stiffness_database(p5); }).find("regions[0].where.left: unknown field") != std::string::npos);
}

TEST_CASE("scan.skull: offset by the regional depth and scaled toward the centre (sphere)") {
    const double R = 100;
    const ScanMesh s = sphere_mesh(Eigen::Vector3d::Zero(), R, 90, 128);
    const Landmarks lm = sphere_landmarks(R);
    // Two regions: "upper" above the eyes (depth 6 mm), "rest" (depth 12 mm, mandible).
    const std::string db = write_db("two.json",
        "[{\"name\": \"upper\", \"modulus_kpa\": 40, \"depth_mm\": 6, \"where\": {\"above\": {\"level\": \"eye\", \"offset_mm\": 10}}},"
        " {\"name\": \"rest\", \"modulus_kpa\": 15, \"depth_mm\": 12, \"mandible\": true, \"where\": {}}]");
    ScanRangeOptions o;
    o.axis_x = 0;
    o.axis_z = 0;
    o.rows = 81;
    o.cols = 128;
    o.stiffness_db = db;
    o.skull = "offset";
    o.modulus_blend_mm = 0;  // region values exactly (blending tested below)
    const RangeImage r = scan_mesh(s, lm, o, silent_progress());
    const double eye_y = lm.at("eye_center_l").y();
    int checked = 0;
    for (int i = 0; i < r.rows; ++i) {
        const double y = r.y0 + i * r.dy;
        if (std::fabs(y) > 0.85 * R) continue;
        for (int j = 0; j < r.cols; ++j) {
            const int reg = r.region(i, j);
            REQUIRE(reg >= 0);
            CHECK(reg == (y >= eye_y + 10 ? 0 : 1));
            CHECK(r.modulus_kpa(i, j) == (reg == 0 ? 40 : 15));
            CHECK(r.bone_label(i, j) == (reg == 0 ? 1 : 2));
            // Far from the region border (depths smoothed over a few vertices there),
            // the bone is the sphere of radius R - depth.
            if (std::fabs(y - (eye_y + 10)) < 12) continue;
            // Near the poles the skull's facets (the range grid's, rows 2.5 mm
            // apart on a nearly level surface) sag by a few tenths of a mm.
            if (std::fabs(y) > 0.8 * R) continue;
            const double d = reg == 0 ? 6 : 12;
            const double expected = std::sqrt((R - d) * (R - d) - y * y);
            CHECK(r.bone_radius(i, j) == doctest::Approx(expected).epsilon(0.005));
            ++checked;
        }
    }
    CHECK(checked > 3000);
    // Blended moduli: unchanged inside a region, between the two values across the border.
    ScanRangeOptions ob = o;
    ob.modulus_blend_mm = 4;
    const RangeImage rb = scan_mesh(s, lm, ob, silent_progress());
    int between = 0;
    for (int i = 0; i < rb.rows; ++i)
        for (int j = 0; j < rb.cols; ++j) {
            if (rb.region(i, j) < 0) continue;
            const double y = rb.y0 + i * rb.dy, m = rb.modulus_kpa(i, j);
            CHECK(m >= 15 - 1e-9);
            CHECK(m <= 40 + 1e-9);
            if (std::fabs(y - (eye_y + 10)) > 6) CHECK(m == doctest::Approx(rb.region(i, j) == 0 ? 40 : 15));
            else between += m > 15.5 && m < 39.5;
        }
    CHECK(between >= 2 * rb.cols);

    o.skull = "scaled";
    o.skull_scale = 0.8;
    const RangeImage q = scan_mesh(s, lm, o, silent_progress());
    // Scaling toward c (on the axis at eye height) by 0.8: a sphere of radius 0.8 R about 0.2 c.
    for (int i = 0; i < q.rows; ++i) {
        const double y = q.y0 + i * q.dy, dy = y - 0.2 * eye_y;
        if (std::fabs(dy) > 0.75 * R || std::fabs(y) > 0.9 * R) continue;
        for (int j = 0; j < q.cols; j += 7) CHECK(q.bone_radius(i, j) == doctest::Approx(std::sqrt(0.64 * R * R - dy * dy)).epsilon(0.005));
    }
    CHECK(error_of([&] { ScanRangeOptions b = o; b.skull = "cube"; scan_mesh(s, lm, b, silent_progress()); }).find("skull") != std::string::npos);
}

TEST_CASE("scan.skull: a shell inside the skin facing inward (a mouth bag) does not lift the bone to the skin") {
    // A scan mesh's inner shells (mouth socket, the lips' inner faces, eye
    // sockets) face the cavity, toward the axis; moved "inward" along their own
    // normals they land in front of the skin. The skull comes from the skin the
    // rays saw, so the bone stays the offset sphere.
    const double R = 100;
    ScanMesh s = sphere_mesh(Eigen::Vector3d::Zero(), R, 90, 128);
    ScanMesh bag = sphere_mesh(Eigen::Vector3d::Zero(), R - 14, 60, 96);  // moved 12 mm "inward": 2 mm under the skin
    bag.F.col(1).swap(bag.F.col(2));  // facing the centre
    s = merge(s, bag);
    const Landmarks lm = sphere_landmarks(R);
    const std::string db = write_db("one.json", "[{\"name\": \"all\", \"modulus_kpa\": 20, \"depth_mm\": 12, \"where\": {}}]");
    ScanRangeOptions o;
    o.axis_x = 0;
    o.axis_z = 0;
    o.rows = 81;
    o.cols = 128;
    o.stiffness_db = db;
    o.skull = "offset";
    const RangeImage r = scan_mesh(s, lm, o, silent_progress());
    int checked = 0;
    for (int i = 0; i < r.rows; ++i) {
        const double y = r.y0 + i * r.dy;
        if (std::fabs(y) > 0.8 * R) continue;
        for (int j = 0; j < r.cols; ++j) {
            CHECK(r.skin_radius(i, j) == doctest::Approx(std::sqrt(R * R - y * y)).epsilon(0.005));
            CHECK(r.bone_radius(i, j) == doctest::Approx(std::sqrt((R - 12) * (R - 12) - y * y)).epsilon(0.005));
            ++checked;
        }
    }
    CHECK(checked > 5000);
}

TEST_CASE("scan.orientation: explicit axes, landmarks, units") {
    CHECK(rotation_from_axes(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY()).isApprox(
        (Eigen::Matrix3d() << 1, 0, 0, 0, 0, 1, 0, -1, 0).finished()));
    CHECK(unit_to_mm("dm") == 100);
    CHECK(error_of([] { unit_to_mm("inch"); }).find("inch") != std::string::npos);
    CHECK(error_of([] { parse_axis("up", "up"); }).find("up") != std::string::npos);
    // Landmarks of a face in a z-up frame with the face toward -y: recovered exactly.
    Landmarks lm = sphere_landmarks(100);
    const Eigen::Matrix3d to_file = (Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();  // head -> file
    Landmarks file;
    for (const auto& kv : lm) file[kv.first] = to_file * kv.second;
    const Eigen::Matrix3d R = rotation_from_landmarks(file);
    // Up from the eyes-mouth line: within 1.2 degrees here (mouth corners less lateral than the eyes).
    CHECK((R * to_file - Eigen::Matrix3d::Identity()).norm() < 0.03);
    bool snapped = false;
    CHECK((snap_rotation(R, 15, &snapped) * to_file).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    CHECK(snapped);
}
