// The threaded stages of the volume scan (phantom slices, smoothing, the head
// mask, the skin rays, the tissue layers: each a core/parallel_for) give the
// same bits whatever the number of threads. A coarse phantom keeps it small
// enough to run under ThreadSanitizer in CI (scripts/test.sh --ci).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "acquire/volume/head_phantom.hpp"
#include "acquire/volume/read_volume_head.hpp"
#include "acquire/volume/scan_volume.hpp"

#include <cstring>
#include <vector>

using namespace mimik;

namespace {

// Bit for bit, so that NaN (no skin, no bone) compares equal to NaN.
template <class M>
bool same_bits(const M& a, const M& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * size_t(a.size())) == 0;
}

bool same_layers(const std::vector<std::vector<TissueLayer>>& a, const std::vector<std::vector<TissueLayer>>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].size() != b[i].size()) return false;
        for (size_t k = 0; k < a[i].size(); ++k)
            if (a[i][k].tissue != b[i][k].tissue ||
                std::memcmp(&a[i][k].length_mm, &b[i][k].length_mm, sizeof(double)) != 0)
                return false;
    }
    return true;
}

}  // namespace

TEST_CASE("a coarse phantom scanned with 1, 2 and 3 threads: the same CT, colour and range image, bit for bit") {
    // 2.5 x 3 mm voxels: the demo bake's coarsest phantom (docs/cli.md's examples use it too).
    auto phantom = [](int threads) {
        PhantomOptions o;
        o.voxel_mm = 2.5;
        o.slice_mm = 3.0;
        o.threads = threads;
        return make_phantom(o);
    };
    auto scan = [](const Phantom& ph, int threads) {
        VolumeScanOptions o;
        o.threads = threads;
        VolumeScanReport rep;
        const RangeImage R = scan_volume(volume_head_from_phantom(ph), o, silent_progress(), &rep);
        return R;
    };
    const Phantom p1 = phantom(1);
    const RangeImage r1 = scan(p1, 1);
    REQUIRE(r1.rows > 50);
    REQUIRE(r1.cols > 100);
    REQUIRE(!r1.layers.empty());
    for (int threads : {2, 3}) {
        CAPTURE(threads);
        const Phantom p = phantom(threads);
        CHECK(p.ct.hu == p1.ct.hu);
        REQUIRE(p.colour.images.size() == p1.colour.images.size());
        for (size_t s = 0; s < p.colour.images.size(); ++s) CHECK(p.colour.images[s].pixels == p1.colour.images[s].pixels);
        const RangeImage r = scan(p, threads);
        CHECK(same_bits(r.skin_radius, r1.skin_radius));
        CHECK(same_bits(r.bone_radius, r1.bone_radius));
        CHECK(same_bits(r.bone_label, r1.bone_label));
        CHECK(same_bits(r.feature, r1.feature));
        CHECK(same_layers(r.layers, r1.layers));
        CHECK(r.colour.pixels == r1.colour.pixels);
        CHECK(r.axis_x == r1.axis_x);
        CHECK(r.axis_z == r1.axis_z);
    }
}
