// The decimated copy for rendering (baker/bake/render_lod) on the synthetic
// head: at most the target, close to it, the same nodes, consistent
// orientation, a surface within a millimetre or so of the full one; and in
// the written file (LODT), renumbered with the nodes.
#include <doctest/doctest.h>

#include "bake/bake_expressions.hpp"
#include "bake/render_lod.hpp"
#include "bake/to_asset.hpp"
#include "core/error.hpp"
#include "mimik.h"
#include "synthetic_head.hpp"
#include "write/mimik_writer.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>

using namespace mimik;

namespace {

// Distance from p to triangle abc (mm).
double point_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) {
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double area2 = n.squaredNorm();
    if (area2 > 0) {
        // The projection, if inside the triangle.
        const Eigen::Vector3d q = p - (p - a).dot(n) / area2 * n;
        const double u = (b - q).cross(c - q).dot(n), v = (c - q).cross(a - q).dot(n), w = (a - q).cross(b - q).dot(n);
        if (u >= 0 && v >= 0 && w >= 0) return (p - q).norm();
    }
    auto segment = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& e) {
        const Eigen::Vector3d d = e - s;
        const double t = d.squaredNorm() > 0 ? std::clamp((p - s).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        return (p - (s + t * d)).norm();
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

}  // namespace

TEST_CASE("render lod: a decimated copy over the same nodes, close to the surface") {
    const HeadModel head = test::make_synthetic_head();
    const Eigen::Index full = head.F.rows();
    const int target = int(full / 4);
    const TriangleList lod = decimate_for_rendering(head.V, head.F, target);
    std::printf("synthetic head: %ld triangles -> %ld (target %d)\n", long(full), long(lod.rows()), target);
    CHECK(lod.rows() <= target);
    CHECK(lod.rows() >= target - 2);  // one collapse removes two triangles (one at a border)
    // Same nodes; no triangle twice; orientation kept (the copy's face normal
    // agrees with the full mesh's vertex normals there).
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(head.V.rows(), 3);
    for (Eigen::Index t = 0; t < full; ++t) {
        const Eigen::Vector3d a = head.V.row(head.F(t, 0)), b = head.V.row(head.F(t, 1)), c = head.V.row(head.F(t, 2));
        const Eigen::Vector3d n = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) N.row(head.F(t, k)) += n.transpose();
    }
    std::set<std::array<uint32_t, 3>> seen;
    int disagreeing = 0;
    for (Eigen::Index t = 0; t < lod.rows(); ++t) {
        std::array<uint32_t, 3> k = {lod(t, 0), lod(t, 1), lod(t, 2)};
        for (uint32_t v : k) REQUIRE(v < uint32_t(head.V.rows()));
        std::array<uint32_t, 3> sorted = k;
        std::sort(sorted.begin(), sorted.end());
        CHECK(seen.insert(sorted).second);
        const Eigen::Vector3d a = head.V.row(k[0]), b = head.V.row(k[1]), c = head.V.row(k[2]);
        const Eigen::Vector3d n = (b - a).cross(c - a);
        const Eigen::Vector3d vn = (N.row(k[0]) + N.row(k[1]) + N.row(k[2])).transpose();
        disagreeing += n.dot(vn) <= 0;
    }
    CHECK(disagreeing == 0);
    // Every node of the full mesh lies close to the copy's surface, on a head
    // of 2.5 mm spacing reduced 4x (edges of ~5 mm): measured mean 0.043 mm,
    // max 3.6 mm (at the border's corners); bounds: a tenth of a spacing on
    // average, two spacings at most.
    double sum = 0, worst = 0;
    for (Eigen::Index i = 0; i < head.V.rows(); ++i) {
        const Eigen::Vector3d p = head.V.row(i);
        double best = 1e30;
        for (Eigen::Index t = 0; t < lod.rows(); ++t)
            best = std::min(best, point_triangle(p, head.V.row(lod(t, 0)), head.V.row(lod(t, 1)), head.V.row(lod(t, 2))));
        sum += best;
        worst = std::max(worst, best);
    }
    std::printf("  node distance to the copy: mean %.3f mm, max %.3f mm\n", sum / double(head.V.rows()), worst);
    CHECK(sum / double(head.V.rows()) < 0.25);
    CHECK(worst < 5.0);
    CHECK_THROWS_AS(decimate_for_rendering(head.V, head.F, 0), Error);
}

TEST_CASE("render lod: every connected part keeps its share; non-manifold triangles are kept") {
    // The synthetic head and, apart from it, a small cap (a 10 mm sphere's
    // 9 x 9 grid of nodes, 128 triangles: under 4 % of the whole, as an
    // eyeball cap is of a head) with one extra triangle on an inner edge of
    // the cap (three triangles on one edge: non-manifold). In one global order
    // of quadric errors a part keeps what its curvature earns, not its share:
    // this cap kept 97 of its 128 triangles and the fin was dropped, while the
    // demo head's flatter eyeball caps vanished from its copy altogether.
    const HeadModel head = test::make_synthetic_head();
    const Eigen::Index hv = head.V.rows(), hf = head.F.rows();
    const int side = 9;
    Eigen::MatrixXd V(hv + side * side + 1, 3);
    V.topRows(hv) = head.V;
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            const double th = 0.9 * (i - 4) / 4.0, ph = 0.9 * (j - 4) / 4.0;
            V.row(hv + i * side + j) << 400 + 10 * std::sin(th) * std::cos(ph), 10 * std::sin(ph),
                10 * std::cos(th) * std::cos(ph);
        }
    V.row(hv + side * side) << 400, 0, 25;  // the fin's tip, off the cap
    std::vector<std::array<int, 3>> cap;
    for (int i = 0; i + 1 < side; ++i)
        for (int j = 0; j + 1 < side; ++j) {
            const int a = int(hv) + i * side + j, b = a + side, c = a + 1, d = a + side + 1;
            cap.push_back({a, b, d});
            cap.push_back({a, d, c});
        }
    Eigen::MatrixXi F(hf + Eigen::Index(cap.size()) + 1, 3);
    F.topRows(hf) = head.F;
    for (size_t t = 0; t < cap.size(); ++t) F.row(hf + Eigen::Index(t)) << cap[t][0], cap[t][1], cap[t][2];
    const int centre = int(hv) + 4 * side + 4;  // the inner edge (centre, centre + side + 1)
    const std::array<uint32_t, 3> fin = {uint32_t(centre), uint32_t(centre + side + 1), uint32_t(hv + side * side)};
    F.row(F.rows() - 1) << int(fin[0]), int(fin[1]), int(fin[2]);
    const int target = int(F.rows() / 4);
    const TriangleList lod = decimate_for_rendering(V, F, target);
    long on_cap = 0, fins = 0;
    for (Eigen::Index t = 0; t < lod.rows(); ++t) {
        on_cap += lod(t, 0) >= uint32_t(hv) && lod(t, 1) >= uint32_t(hv) && lod(t, 2) >= uint32_t(hv);
        fins += lod(t, 0) == fin[0] && lod(t, 1) == fin[1] && lod(t, 2) == fin[2];
    }
    std::printf("head + cap: %ld triangles -> %ld (target %d), %ld on the cap (of %zu)\n", long(F.rows()),
                long(lod.rows()), target, on_cap, cap.size() + 1);
    CHECK(lod.rows() <= target);
    CHECK(fins == 1);
    // The cap's share of the target is 128 / 4 = 32; the fin's nodes never
    // collapse, so a little more may remain, never nothing.
    CHECK(on_cap >= 16);
    CHECK(on_cap <= long(cap.size()) / 2);
}

TEST_CASE("render lod: the written file carries the copy, renumbered with its nodes") {
    const HeadModel head = test::make_synthetic_head();
    const ExpressionBake b = bake_expressions(head);
    AssetOptions ao;
    ao.keep_muscle_fields = ao.keep_force_fields = ao.keep_au_fields = false;
    ao.render_lod_triangles = {int(head.F.rows() / 3), int(head.F.rows() * 2)};  // the second is no copy
    const MimikAsset asset = to_asset(head, b, ao);
    REQUIRE(asset.render_lods.size() == 1);
    WriteOptions wo;
    wo.node_order = WriteOptions::NodeOrder::Spatial;
    const std::vector<uint8_t> bytes = encode_mimik(asset, wo);
    mimik_avatar* a = nullptr;
    REQUIRE(mimik_load_memory(bytes.data(), bytes.size(), nullptr, &a) == MIMIK_SUCCESS);
    REQUIRE(mimik_lod_count(a) == 1);
    uint32_t count = 0;
    const uint32_t* t = mimik_lod_triangles(a, 0, &count);
    CHECK(count == uint32_t(asset.render_lods[0].rows()));
    // The same triangles by position: the file's nodes are renumbered.
    const float* p = mimik_rest_positions(a);
    std::set<std::array<int64_t, 3>> in_file, in_asset;
    auto key = [](float x, float y, float z) { return int64_t(std::lround(x * 64)) * 1000003 * 1000003 + int64_t(std::lround(y * 64)) * 1000003 + int64_t(std::lround(z * 64)); };
    auto tri = [&](int64_t k0, int64_t k1, int64_t k2) {
        std::array<int64_t, 3> k = {k0, k1, k2};
        while (k[0] > k[1] || k[0] > k[2]) k = {k[1], k[2], k[0]};  // rotation keeps the winding
        return k;
    };
    for (uint32_t i = 0; i < count; ++i) {
        int64_t k[3];
        for (int c = 0; c < 3; ++c) k[c] = key(p[3 * t[3 * i + c]], p[3 * t[3 * i + c] + 1], p[3 * t[3 * i + c] + 2]);
        in_file.insert(tri(k[0], k[1], k[2]));
    }
    for (Eigen::Index i = 0; i < asset.render_lods[0].rows(); ++i) {
        int64_t k[3];
        for (int c = 0; c < 3; ++c) {
            const uint32_t v = asset.render_lods[0](i, c);
            k[c] = key(asset.V(v, 0), asset.V(v, 1), asset.V(v, 2));
        }
        in_asset.insert(tri(k[0], k[1], k[2]));
    }
    CHECK(in_file == in_asset);
    mimik_free(a);
}
