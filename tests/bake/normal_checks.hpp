#pragma once
// Blended normal deltas against the runtime's recomputed normals on a written
// file, for the bake tests (the synthetic head, the phantom, james, the ICT
// head); mimik-bench FILE prints the same figures for any baked face.
#include "mimik.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mimik::test {

struct NormalAngles {
    double mean = 0, max = 0;  // degrees
};

// Angles between the unit normals a and b of n nodes; nodes whose first normal
// is zero (on no triangle) are left out.
inline NormalAngles normal_angles(const std::vector<float>& a, const std::vector<float>& b) {
    NormalAngles r;
    size_t counted = 0;
    for (size_t i = 0; i + 2 < a.size(); i += 3) {
        if (a[i] == 0 && a[i + 1] == 0 && a[i + 2] == 0) continue;
        const double dot = double(a[i]) * b[i] + double(a[i + 1]) * b[i + 1] + double(a[i + 2]) * b[i + 2];
        const double cx = double(a[i + 1]) * b[i + 2] - double(a[i + 2]) * b[i + 1];
        const double cy = double(a[i + 2]) * b[i] - double(a[i]) * b[i + 2];
        const double cz = double(a[i]) * b[i + 1] - double(a[i + 1]) * b[i];
        const double deg = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) * 180.0 / 3.14159265358979;
        r.mean += deg;
        r.max = std::max(r.max, deg);
        ++counted;
    }
    if (counted) r.mean /= double(counted);
    return r;
}

// The stored rest normals against the recomputed ones.
inline NormalAngles rest_normal_error(const mimik_avatar* a) {
    const size_t n = size_t(mimik_node_count(a)) * 3;
    std::vector<float> recomputed(n);
    REQUIRE(mimik_rest_normals(a) != nullptr);
    REQUIRE(mimik_compute_normals(a, mimik_rest_positions(a), recomputed.data(), recomputed.size()) == MIMIK_SUCCESS);
    return normal_angles(recomputed, std::vector<float>(mimik_rest_normals(a), mimik_rest_normals(a) + n));
}

// A mix's blended normals (MIMIK_NORMALS_BLEND) against the normals of its
// blended surface (MIMIK_NORMALS_RECOMPUTE).
inline NormalAngles blended_normal_error(const mimik_avatar* a, const std::vector<mimik_term>& terms) {
    const size_t n = size_t(mimik_node_count(a)) * 3;
    std::vector<float> recomputed(n), blended(n), positions(n);
    mimik_blend_terms_desc d{};
    d.terms = terms.data();
    d.term_count = uint32_t(terms.size());
    d.positions = positions.data();
    d.positions_count = positions.size();
    d.normals = recomputed.data();
    d.normals_count = recomputed.size();
    d.normal_mode = MIMIK_NORMALS_RECOMPUTE;
    REQUIRE(mimik_blend_terms(a, &d) == MIMIK_SUCCESS);
    d.normals = blended.data();
    d.normal_mode = MIMIK_NORMALS_BLEND;
    REQUIRE(mimik_blend_terms(a, &d) == MIMIK_SUCCESS);
    return normal_angles(recomputed, blended);
}

}  // namespace mimik::test
