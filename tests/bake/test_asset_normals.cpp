// The written file's normals against the runtime's recomputed normals on the
// synthetic head: the stored rest normals are the recomputed ones, a field's
// blended normal deltas are exact at weight 1, and mixes stay within a
// fraction of a degree on average (mimik-bench FILE prints the same figures
// for a baked face: james and the demo in docs/runtime.md).
#include <doctest/doctest.h>

#include "bake/bake_expressions.hpp"
#include "bake/to_asset.hpp"
#include "mimik.h"
#include "normal_checks.hpp"
#include "synthetic_head.hpp"
#include "write/mimik_writer.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

using namespace mimik;


TEST_CASE("asset normals: stored rest normals and blended deltas agree with recomputed normals") {
    const HeadModel head = test::make_synthetic_head();
    const ExpressionBake b = bake_expressions(head);
    AssetOptions ao;
    ao.keep_muscle_fields = ao.keep_force_fields = false;
    const std::vector<uint8_t> bytes = encode_mimik(to_asset(head, b, ao));
    mimik_avatar* a = nullptr;
    REQUIRE(mimik_load_memory(bytes.data(), bytes.size(), nullptr, &a) == MIMIK_SUCCESS);
    const test::NormalAngles rest = test::rest_normal_error(a);
    std::printf("rest normals, stored vs recomputed: mean %.5f deg, max %.5f deg\n", rest.mean, rest.max);
    CHECK(rest.max < 0.01);
    auto compare = [&](const std::vector<mimik_term>& terms) { return test::blended_normal_error(a, terms); };
    std::vector<mimik_term> mix;
    for (uint32_t e = 0; e < mimik_emotion_count(a); ++e) {
        const test::NormalAngles one = compare({{MIMIK_FIELD_EMOTION, e, 1.0f}}), half = compare({{MIMIK_FIELD_EMOTION, e, 0.5f}});
        std::printf("%-10s blended vs recomputed normals: at 1 mean %.4f max %.3f deg, at 0.5 mean %.4f max %.3f deg\n",
                    mimik_emotion_name(a, e), one.mean, one.max, half.mean, half.max);
        // Exact at weight 1 but for the int16/float16 quantisation of the
        // deltas (0.001 per component, about 0.06 degrees).
        CHECK(one.mean < 0.01);
        CHECK(one.max < 0.2);
        CHECK(half.mean < 1.0);
        mix.push_back({MIMIK_FIELD_EMOTION, e, 1.0f / 6.0f});
    }
    const test::NormalAngles equal = compare(mix);
    std::printf("equal mix: mean %.4f max %.3f deg\n", equal.mean, equal.max);
    CHECK(equal.mean < 1.0);
    mimik_free(a);
}
