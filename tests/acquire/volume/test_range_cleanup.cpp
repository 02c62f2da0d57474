// The shared range-image cleanup (acquire/common/clean_range_image) and the
// measurement behind its two constants. On raw range images of real surfaces
// (the phantom's CT, which has partial-volume edges and ears, and the james
// scan when the shared data is there), with the cleanup switched off:
//   - the spike score of every ray (how far it stands out along both its row and
//     its column), as percentiles, and how many rays each candidate threshold
//     would reject;
//   - spikes of known height injected at random rays: the fraction found;
//   - the enclosed NaN regions real data leaves, by area.
// The figures are printed each run; the checks hold the chosen kSpikeMm and
// kMaxHoleMm2 to them (docs/volume.md, "Range image cleanup").
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "acquire/common/clean_range_image.hpp"
#include "acquire/volume/head_phantom.hpp"
#include "acquire/volume/scan_volume.hpp"
#include "acquire/scan/scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sys/stat.h>
#include <vector>

using namespace mimik;

namespace {

constexpr double kPi = 3.14159265358979323846;

RangeCleanupOptions no_cleanup() {
    RangeCleanupOptions o;
    o.spike_mm = std::numeric_limits<double>::infinity();
    o.max_hole_mm2 = 0;
    return o;
}

const RangeImage& phantom_raw() {
    static const RangeImage r = [] {
        VolumeScanOptions o;
        o.cleanup = no_cleanup();
        o.smooth_skin = false;
        return scan_volume(volume_head_from_phantom(make_phantom()), o, silent_progress());
    }();
    return r;
}

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[size_t(p * double(v.size() - 1))];
}

struct SpikeFigures {
    double p999 = 0, p9999 = 0, max = 0;
    int rays = 0;
    int rejected_at_limit = 0;           // clean rays above kSpikeMm
    double found_at_2x = 0;              // fraction of injected spikes of height 2 kSpikeMm found
};

// Spike scores of a clean image and detection of injected spikes.
SpikeFigures measure_spikes(const std::string& name, const RangeImage& raw) {
    SpikeFigures f;
    const Eigen::MatrixXd s = range_spike_scores(raw);
    std::vector<double> v;
    for (int i = 0; i < s.size(); ++i)
        if (std::isfinite(s(i))) v.push_back(s(i));
    f.rays = int(v.size());
    f.p999 = percentile(v, 0.999);
    f.p9999 = percentile(v, 0.9999);
    f.max = percentile(v, 1.0);
    std::printf("%s: %d rays; spike score 99.9%% %.2f mm, 99.99%% %.2f mm, max %.2f mm\n", name.c_str(), f.rays, f.p999,
                f.p9999, f.max);
    std::printf("%s: clean rays rejected at threshold", name.c_str());
    for (double t : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0}) {
        const long n = std::count_if(v.begin(), v.end(), [&](double x) { return x > t; });
        std::printf("  %.1f mm: %ld", t, n);
        if (t == kSpikeMm) f.rejected_at_limit = int(n);
    }
    std::printf("\n");
    // Where the clean rays above the limit are: the sides (|theta| > 60 degrees: ears) or the face.
    int sides = 0, above = 0;
    for (int i = 0; i < raw.rows; ++i)
        for (int j = 0; j < raw.cols; ++j)
            if (std::isfinite(s(i, j)) && s(i, j) > kSpikeMm) {
                ++above;
                sides += std::abs(std::remainder(raw.theta0 + j * raw.dtheta, 2 * kPi)) > kPi / 3;
            }
    std::printf("%s: of the %d clean rays above %.1f mm, %d are on the sides (|theta| > 60 degrees)\n", name.c_str(), above,
                kSpikeMm, sides);
    // Injected spikes: every 97th finite ray (isolated), +-height alternately.
    std::printf("%s: injected spikes found (threshold %.1f mm) at height", name.c_str(), kSpikeMm);
    for (double height : {1.0, 2.0, 3.0, 5.0, 10.0, 2 * kSpikeMm}) {
        RangeImage r = raw;
        std::vector<int> where;
        int k = 0;
        for (int i = 2; i < r.rows - 2; i += 5)
            for (int j = 0; j < r.cols; j += 7)
                if (std::isfinite(r.skin_radius(i, j)) && std::isfinite(s(i, j)) && (k++ % 13) == 0) {
                    r.skin_radius(i, j) += (where.size() % 2 ? -height : height);
                    where.push_back(i * r.cols + j);
                }
        const Eigen::MatrixXd s2 = range_spike_scores(r);
        int found = 0;
        for (int w : where) found += s2(w / r.cols, w % r.cols) > kSpikeMm;
        const double frac = where.empty() ? 0 : double(found) / double(where.size());
        std::printf("  %.1f mm: %.3f", height, frac);
        if (height == 2 * kSpikeMm) f.found_at_2x = frac;
    }
    std::printf(" (of %d each)\n", int(v.size() / 455));
    return f;
}

struct HoleFigures {
    double largest_enclosed_mm2 = 0;
    int enclosed = 0;
};

// Areas of the enclosed NaN regions (see clean_range_image) of a raw image.
HoleFigures measure_holes(const std::string& name, const RangeImage& raw) {
    RangeImage r = raw;
    RangeCleanupOptions o = no_cleanup();
    o.max_hole_mm2 = 1e12;  // fill everything enclosed, to see the areas
    const RangeCleanupReport all = clean_range_image(r, o);
    HoleFigures h;
    h.enclosed = all.holes;
    h.largest_enclosed_mm2 = all.largest_filled_mm2;
    std::printf("%s: %d enclosed NaN regions, %d rays, the largest %.0f mm^2; %d rays open or outside\n", name.c_str(),
                all.holes, all.filled, all.largest_filled_mm2, all.missing);
    RangeImage c = raw;
    const RangeCleanupReport real = clean_range_image(c);
    std::printf("%s: the cleanup as used: %d spikes, %d holes filled (largest %.0f mm^2, limit %.0f), %d rays left NaN\n",
                name.c_str(), real.spikes, real.holes, real.largest_filled_mm2, kMaxHoleMm2, real.missing);
    return h;
}

}  // namespace

TEST_CASE("range cleanup: a spike, a hole, an open region, the wrap-around") {
    RangeImage r;
    r.rows = 20;
    r.cols = 64;
    r.dy = 1.5;
    r.dtheta = 2 * kPi / r.cols;
    r.theta0 = -kPi;
    r.skin_radius.resize(r.rows, r.cols);
    // A smooth surface: radius 90 + 5 cos(theta) + 0.2 y (mm).
    auto truth = [&](int i, int j) { return 90 + 5 * std::cos(r.theta0 + j * r.dtheta) + 0.2 * (i * r.dy); };
    for (int i = 0; i < r.rows; ++i)
        for (int j = 0; j < r.cols; ++j) r.skin_radius(i, j) = truth(i, j);
    r.skin_radius(10, 20) += 6;                                         // a spike
    for (int i = 5; i <= 7; ++i)
        for (int j = 62; j < 66; ++j) r.skin_radius(i, j % r.cols) = NAN;  // a hole across the seam
    for (int j = 30; j < 34; ++j) r.skin_radius(19, j) = NAN;          // open at the top row
    const RangeCleanupReport rep = clean_range_image(r);
    CHECK(rep.spikes == 1);
    CHECK(rep.holes == 2);  // the spike's cell and the seam hole
    CHECK(rep.filled == 13);
    CHECK(rep.missing == 4);
    CHECK(std::isnan(r.skin_radius(19, 31)));
    // Harmonic filling of a smooth field: close to the truth.
    CHECK(r.skin_radius(10, 20) == doctest::Approx(truth(10, 20)).epsilon(0.002));
    CHECK(r.skin_radius(6, 63) == doctest::Approx(truth(6, 63)).epsilon(0.002));
    CHECK(r.skin_radius(6, 0) == doctest::Approx(truth(6, 0)).epsilon(0.002));
    // A hole larger than the area limit stays.
    RangeImage big = r;
    for (int i = 3; i <= 16; ++i)
        for (int j = 10; j < 20; ++j) big.skin_radius(i, j) = NAN;  // 140 cells x 1.5 mm x ~9 mm > 400 mm^2
    const RangeCleanupReport rb = clean_range_image(big);
    CHECK(rb.holes == 0);
    CHECK(rb.missing == 140 + 4);
}

TEST_CASE("range cleanup: the measurement behind the constants (phantom CT)") {
    const RangeImage& raw = phantom_raw();
    const SpikeFigures f = measure_spikes("phantom CT", raw);
    // Real skin is hardly rejected (ear rims: about 0.15 % of the rays) ...
    CHECK(f.rejected_at_limit <= f.rays / 500);
    // ... and spikes twice the limit are found.
    CHECK(f.found_at_2x > 0.97);
    const HoleFigures h = measure_holes("phantom CT", raw);
    CHECK(h.largest_enclosed_mm2 <= kMaxHoleMm2);
}

TEST_CASE("range cleanup: the measurement behind the constants (james scan)") {
    const std::string dir = std::string(MIMIK_SHARED_DATA_DIR) + "/scans/james";
    struct stat st;
    if (stat((dir + "/james.obj").c_str(), &st) != 0) {
        MESSAGE("SKIP: " << dir << "/james.obj not found");
        return;
    }
    ScanImportOptions io;
    io.landmarks = load_landmarks(dir + "/james.ljson");
    ScanImportReport rep;
    const ScanMesh mesh = import_scan(dir + "/james.obj", io, &rep, silent_progress());
    ScanRangeOptions ro;
    ro.cleanup = no_cleanup();
    const RangeImage raw = scan_mesh(mesh, rep.landmarks, ro, silent_progress());
    const SpikeFigures f = measure_spikes("james scan", raw);
    CHECK(f.rejected_at_limit <= f.rays / 200);  // a real scan: hair and a few noisy rays
    CHECK(f.found_at_2x > 0.95);
    const HoleFigures h = measure_holes("james scan", raw);
    CHECK(h.enclosed > 0);
}

int main(int argc, char** argv) {
    doctest::Context context(argc, argv);
    return context.run();
}
