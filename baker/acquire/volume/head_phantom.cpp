// The built-in head phantom: analytic anatomy (blended ellipsoids and capsules)
// sampled into a CT in HU and colour cryosection slices. See docs/phantom.md.
#include "acquire/volume/head_phantom.hpp"

#include "core/parallel_for.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

namespace mimik {

namespace {

using V3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// HU of the phantom's tissues (typical values of formats/tissue_hu.json classes).
constexpr float kAirHu = -1000, kSkinHu = 55, kFatHu = -100, kMuscleHu = 45, kEyeHu = 10, kBrainHu = 35,
                kBoneHu = 1100, kTeethHu = 2000;

// Ellipsoid, first-order distance (Quilez): exact on the surface, ~mm nearby.
inline double ellipsoid(const V3& p, const V3& c, const V3& r) {
    const V3 d = p - c;
    const double k0 = d.cwiseQuotient(r).norm();
    const double k1 = d.cwiseQuotient(r.cwiseProduct(r)).norm();
    if (k1 < 1e-12) return -r.minCoeff();
    return k0 * (k0 - 1) / k1;
}

inline double sphere(const V3& p, const V3& c, double r) { return (p - c).norm() - r; }

// Capsule with radius varying linearly from ra (at a) to rb (at b).
inline double cone_capsule(const V3& p, const V3& a, double ra, const V3& b, double rb) {
    const V3 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
}

// Polynomial smooth minimum / maximum with blend width k (mm).
inline double smin(double a, double b, double k) {
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}
inline double smax(double a, double b, double k) { return -smin(-a, -b, k); }

inline double gauss(const V3& p, const V3& c, double sigma) {
    return std::exp(-(p - c).squaredNorm() / (2 * sigma * sigma));
}

// Mirror x to the subject's side of the feature (for left/right pairs).
inline V3 mirror(const V3& p) { return V3(std::abs(p.x()), p.y(), p.z()); }

inline double coverage(double d, double h) { return std::clamp(0.5 - d / h, 0.0, 1.0); }

// Skull base: the cranial vault exists above this height (mm) at depth z.
inline double skull_base_y(double z) { return -6 - 0.35 * std::max(0.0, -z); }

// Dental arch ring in the x-z plane, half-width w (mm).
inline double arch(const V3& p, double cz, double rx, double rz, double w) {
    const double q = std::hypot(p.x() / rx, (p.z() - cz) / rz);
    return std::abs(q - 1) * 0.5 * (rx + rz) - w;
}

const V3 kEyeL(33, 0, 60);
constexpr double kEyeRadius = 12;
const V3 kCondyleL(42, -16, 4);

}  // namespace

PhantomAnatomy::PhantomAnatomy(bool ears) : ears_(ears) {}

double PhantomAnatomy::skin_base(const V3& p) const {
    double d = ellipsoid(p, V3(0, 22, -12), V3(75, 95, 97));                 // cranium
    d = smin(d, ellipsoid(p, V3(0, -25, 26), V3(62, 60, 62)), 20);          // mid-face
    d = smin(d, ellipsoid(p, V3(0, -78, 12), V3(50, 28, 48)), 16);          // jaw, angle to angle
    d = smin(d, ellipsoid(p, V3(0, -84, 38), V3(42, 26, 44)), 15);          // lower face, front
    d = smin(d, ellipsoid(p, V3(0, -100, 64), V3(24, 16, 22)), 10);         // chin
    d = smin(d, ellipsoid(p, V3(0, 16, 66), V3(54, 11, 22)), 8);            // brow ridge
    d = smax(d, -ellipsoid(p, V3(0, 3, 92), V3(15, 6, 7)), 4);                // nasion: the root of the nose sits in
    const double neck = std::max((std::hypot(p.x() / 52, (p.z() + 14) / 56) - 1) * 54, p.y() + 70);
    return smin(d, neck, 18);
}

double PhantomAnatomy::eye(const V3& p) const { return sphere(mirror(p), kEyeL, kEyeRadius); }

double PhantomAnatomy::skin(const V3& p) const {
    const V3 m = mirror(p);
    double d = skin_base(p);
    d = smin(d, ellipsoid(m, V3(42, -30, 52), V3(24, 22, 20)), 12);  // cheeks
    // Nose: dorsum, tip, alae.
    if (std::abs(p.x()) < 40 && p.y() > -70 && p.y() < 20 && p.z() > 50) {
        double n = cone_capsule(p, V3(0, -3, 77), 5, V3(0, -33, 101), 8.5);
        n = smin(n, ellipsoid(p, V3(0, -37, 100), V3(12, 10, 11.5)), 4);
        n = smin(n, ellipsoid(m, V3(11, -43, 88), V3(7, 7, 9)), 4);
        d = smin(d, n, 7);
    }
    // Lips: two vermilion bodies that meet at the stomion (y = -67.5).
    if (std::abs(p.x()) < 50 && p.y() > -100 && p.y() < -40 && p.z() > 50) {
        const double upper = ellipsoid(p, V3(0, -62.5, 82.5), V3(21, 6, 9));
        const double lower = ellipsoid(p, V3(0, -72.5, 80.5), V3(19, 6, 9.5));
        d = smin(d, std::min(upper, lower), 6);
    }
    // Eye sockets carved, eyeballs and lids put back.
    if (m.x() > 8 && m.x() < 60 && std::abs(p.y()) < 30 && p.z() > 40) {
        d = smax(d, -ellipsoid(m, V3(33, 1, 80), V3(18, 11, 13)), 5);
        const double fissure = 4.5 * (1 - std::pow((m.x() - kEyeL.x()) / 15.0, 2)) - std::abs(p.y() - 0.5);
        const double lid = std::max(sphere(m, kEyeL, kEyeRadius + 1.3), fissure);
        d = smin(d, std::min(eye(p), lid), 1.5);
    }
    if (ears_ && m.x() > 55 && std::abs(p.y() + 14) < 40 && std::abs(p.z() + 8) < 30) {
        double ear = ellipsoid(m, V3(75, -14, -8), V3(7, 30, 17));
        ear = smax(ear, -ellipsoid(m, V3(80.5, -17, -6), V3(4.5, 11, 8)), 2);  // concha
        d = smin(d, ear, 3);
    }
    return d;
}

double PhantomAnatomy::mandible(const V3& p) const {
    const V3 m = mirror(p);
    double outer = ellipsoid(p, V3(0, -86, 30), V3(44, 20, 46));            // body
    outer = smin(outer, ellipsoid(p, V3(0, -99, 58), V3(19, 10, 18)), 6);  // chin (mental protuberance)
    double body = std::max(outer, -(outer + 8));                            // 8 mm of bone, tongue inside
    body = std::max({body, p.y() + 71, -10 - p.z()});
    // Ramus: a plate about 25 mm front to back, 8 mm thick, from the angle to the condyle.
    double ramus = cone_capsule(m, V3(38, -92, -6), 4.5, kCondyleL, 4);
    ramus = std::min(ramus, cone_capsule(m, V3(38, -90, -14), 4, V3(41, -30, -4), 3.5));
    ramus = std::min(ramus, cone_capsule(m, V3(38, -92, 4), 4, V3(44, -34, 16), 3.5));  // to the coronoid
    ramus = std::min(ramus, sphere(m, kCondyleL, 5.5));
    const double lower_teeth = std::max({arch(p, 30, 24, 37, 4), -79 - p.y(), p.y() + 71, 4 - p.z()});
    return std::min({body, ramus, lower_teeth});
}

double PhantomAnatomy::teeth(const V3& p) const {
    const double upper = std::max({arch(p, 30, 26, 40, 4), -67 - p.y(), p.y() + 57, 4 - p.z()});
    const double lower = std::max({arch(p, 30, 24, 37, 4), -79 - p.y(), p.y() + 71, 4 - p.z()});
    return std::min(upper, lower);
}

double PhantomAnatomy::bone(const V3& p) const {
    const V3 m = mirror(p);
    // Cranial vault: a 7 mm shell above the skull base.
    const V3 c(0, 22, -12);
    const double vault = std::max({ellipsoid(p, c, V3(69, 89, 91)), -ellipsoid(p, c, V3(62, 82, 84)),
                                   skull_base_y(p.z()) - p.y()});
    // Facial skeleton: frontal-nasal block, maxilla, zygomas as a 6 mm shell in front.
    double f = ellipsoid(p, V3(0, -10, 48), V3(45, 30, 36));
    f = smin(f, ellipsoid(p, V3(0, -45, 40), V3(40, 24, 40)), 8);
    f = smin(f, ellipsoid(m, V3(46, -22, 50), V3(14, 12, 14)), 6);
    double face = std::max({f, -(f + 6), 20 - p.z(), -64 - p.y(), p.y() - 30});
    double skull = smin(vault, face, 3);
    skull = std::min(skull, cone_capsule(m, V3(54, -14, 34), 3.5, V3(61, -14, 2), 3.5));  // zygomatic arch
    skull = smax(skull, -ellipsoid(m, V3(33, 1, 66), V3(17, 15, 24)), 2);               // orbit
    skull = smax(skull, -ellipsoid(p, V3(0, -30, 80), V3(11, 17, 24)), 2);              // nasal aperture
    // Supraorbital margins and glabella: the frontal bone's ridge under the brows,
    // 6.5 mm under the skin (soft-tissue depth at the brow: supraorbital 7 mm,
    // glabella 5.5 mm; Stephan & Simpson 2008, formats/stiffness_database.json
    // region "brow"), within the skin's brow ridge and above the eyeballs (the
    // orbits' roofs). Without it the orbits' cut left 11 mm of soft tissue at
    // the brow's middle (23 mm along its ray) and 10 mm at the glabella.
    const double supraorbital = std::max({skin_base(p) + 6.5, ellipsoid(p, V3(0, 16, 66), V3(54, 11, 22)),
                                          kEyeL.y() + kEyeRadius + 1 - p.y()});
    skull = std::min(skull, supraorbital);
    skull = std::min(skull, std::max({arch(p, 30, 26, 40, 4), -67 - p.y(), p.y() + 57, 4 - p.z()}));  // upper teeth
    // Cervical vertebrae: 13 mm bodies with 4 mm discs.
    const double seg = std::abs(std::fmod(p.y() + 400, 17.0) - 6.5) - 6.5;
    const double spine = std::max({std::hypot(p.x(), p.z() + 30) - 12, p.y() + 45, seg});
    return std::min({skull, spine, mandible(p)});
}

double PhantomAnatomy::brain(const V3& p) const {
    return std::max(ellipsoid(p, V3(0, 22, -12), V3(61, 81, 83)), skull_base_y(p.z()) + 2 - p.y());
}

double PhantomAnatomy::cavity(const V3& p) const {
    const V3 m = mirror(p);
    double d = cone_capsule(p, V3(0, -200, 0), 8, V3(0, -62, 4), 8);       // airway
    d = std::min(d, cone_capsule(p, V3(0, -62, 4), 8, V3(0, -32, 28), 6)); // pharynx
    d = std::min(d, ellipsoid(p, V3(0, -26, 56), V3(10, 18, 26)));          // nasal cavity
    d = std::min(d, ellipsoid(p, V3(0, -38, 84), V3(8, 6, 10)));            // vestibule
    d = std::min(d, ellipsoid(m, V3(7, -42, 95), V3(3.5, 2.5, 5.5)));       // nostrils
    d = std::min(d, ellipsoid(p, V3(0, -69, 48), V3(20, 2.5, 26)));         // oral cavity
    return d;
}

double PhantomAnatomy::fat_depth_mm(const V3& p) const {
    const V3 m = mirror(p);
    double f = 2.5;
    f += 8.0 * gauss(m, V3(44, -38, 52), 20);    // buccal fat
    f += 4.0 * gauss(p, V3(0, -112, 45), 18);    // submental fat
    f += 3.0 * std::clamp((-100 - p.y()) / 30, 0.0, 1.0);  // neck
    f *= 1 - 0.7 * gauss(p, V3(0, -68, 90), 12);  // lips are mostly orbicularis
    f *= 1 - 0.5 * gauss(p, V3(0, -25, 100), 15); // nose
    return std::max(f, 0.8);
}

Tissue PhantomAnatomy::tissue(const V3& p) const {
    const double s = skin(p);
    if (s > 0) return Tissue::Air;
    if (cavity(p) < 0) return Tissue::Air;
    if (bone(p) < 0) return Tissue::Bone;
    if (s > -skin_thickness_mm()) return Tissue::Skin;
    if (eye(p) < 0 || brain(p) < 0) return Tissue::Muscle;
    if (s > -(skin_thickness_mm() + fat_depth_mm(p))) return Tissue::Fat;
    return Tissue::Muscle;
}

float PhantomAnatomy::hu(const V3& p, double h) const {
    const double s = skin(p);
    if (s > h) return kAirHu;
    double v = kAirHu;
    v += (kSkinHu - v) * coverage(s, h);
    const double t = skin_thickness_mm();
    if (s < h - t) {
        v += (kFatHu - v) * coverage(s + t, h);
        v += (kMuscleHu - v) * coverage(s + t + fat_depth_mm(p), h);
    }
    v += (kEyeHu - v) * coverage(eye(p), h);
    v += (kBrainHu - v) * coverage(brain(p), h);
    v += (kBoneHu - v) * coverage(bone(p), h);
    v += (kTeethHu - v) * coverage(teeth(p), h);
    v += (kAirHu - v) * coverage(cavity(p), h);
    return float(v);
}

void PhantomAnatomy::colour(const V3& p, double h, uint8_t rgb[3]) const {
    static const double gel[3] = {30, 60, 210};
    const double s = skin(p);
    const double a = coverage(s, h);
    if (a <= 0) {
        for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(gel[c]);
        return;
    }
    const V3 m = mirror(p);
    double col[3];
    auto set = [&](double r, double g, double b) { col[0] = r; col[1] = g; col[2] = b; };
    Tissue t = tissue(p);
    if (t == Tissue::Air && s <= 0) t = Tissue::Other;  // internal air
    if (s > 0) t = Tissue::Skin;                          // blended edge pixel: surface colour
    switch (t) {
        case Tissue::Other: set(25, 25, 30); break;
        case Tissue::Fat: set(232, 200, 105); break;
        case Tissue::Muscle:
            if (eye(p) < 0) set(236, 234, 228);
            else if (brain(p) < 0) set(210, 180, 170);
            else set(155, 45, 40);
            break;
        case Tissue::Bone:
            if (teeth(p) < 0) set(250, 250, 244);
            else set(238, 232, 215);
            break;
        default: {
            // Skin surface colour: tone, cheeks, lips, brows, hair, eyes.
            set(222, 170, 138);
            const double cheek = gauss(m, V3(45, -35, 62), 18);
            col[0] += 4 * cheek; col[1] -= 7 * cheek; col[2] -= 5 * cheek;
            const double lips = std::min(ellipsoid(p, V3(0, -62.5, 82.5), V3(21, 6, 9)),
                                         ellipsoid(p, V3(0, -72.5, 80.5), V3(19, 6, 9.5)));
            if (lips < 0.7 && p.z() > 82 && std::abs(p.x()) < 20) set(186, 92, 92);
            const double ax = m.x();
            const double brow_y = 13 + 2.5 * std::sin(kPi * std::clamp((ax - 12) / 40, 0.0, 1.0));
            if (ax > 12 && ax < 52 && std::abs(p.y() - brow_y) < 2.6 - 0.03 * (ax - 12) && p.z() > 40)
                set(80, 56, 40);
            const double hairline = std::clamp(62 - (50 - p.z()) * (97.0 / 80.0), -35.0, 62.0);
            const bool in_ear = ears_ && ellipsoid(m, V3(75, -14, -8), V3(8, 31, 18)) < 0;
            if (p.y() > hairline && !in_ear) set(60, 42, 30);
            const V3 e = m - kEyeL;
            if (e.norm() < kEyeRadius + 0.8) {
                const double cosang = e.z() / e.norm();
                if (cosang > std::cos(9 * kPi / 180)) set(15, 15, 15);
                else if (cosang > std::cos(22 * kPi / 180)) set(90, 68, 45);
                else set(240, 238, 232);
            }
        }
    }
    for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(std::lround(std::clamp(gel[c] + a * (col[c] - gel[c]), 0.0, 255.0)));
}

double PhantomAnatomy::skin_radius(double y, double theta, double ax, double az, double r_max) const {
    const V3 dir(std::sin(theta), 0, std::cos(theta));
    const V3 o(ax, y, az);
    const double step = 0.5;
    for (double r = r_max; r > 0; r -= step) {
        if (skin(o + r * dir) < 0) {
            double lo = r, hi = r + step;  // inside at lo, outside at hi
            for (int it = 0; it < 40; ++it) {
                const double mid = 0.5 * (lo + hi);
                (skin(o + mid * dir) < 0 ? lo : hi) = mid;
            }
            return 0.5 * (lo + hi);
        }
    }
    return kNaN;
}

double PhantomAnatomy::bone_radius(double y, double theta, double ax, double az) const {
    const double rs = skin_radius(y, theta, ax, az);
    if (!std::isfinite(rs)) return kNaN;
    const V3 dir(std::sin(theta), 0, std::cos(theta));
    const V3 o(ax, y, az);
    const double step = 0.2;
    for (double r = rs; r > std::max(0.0, rs - 60); r -= step) {
        if (tissue(o + r * dir) == Tissue::Bone) {
            double lo = r, hi = r + step;  // bone at lo
            for (int it = 0; it < 30; ++it) {
                const double mid = 0.5 * (lo + hi);
                (tissue(o + mid * dir) == Tissue::Bone ? lo : hi) = mid;
            }
            return 0.5 * (lo + hi);
        }
    }
    return kNaN;
}

int PhantomAnatomy::bone_label(double y, double theta, double ax, double az) const {
    const double rb = bone_radius(y, theta, ax, az);
    if (!std::isfinite(rb)) return 0;
    const V3 p = V3(ax, y, az) + (rb - 0.3) * V3(std::sin(theta), 0, std::cos(theta));
    return mandible(p) < 0.5 ? 2 : 1;
}

std::vector<TissueLayer> PhantomAnatomy::layers(double y, double theta, double ax, double az,
                                                double no_bone_depth_mm) const {
    std::vector<TissueLayer> out;
    const double rs = skin_radius(y, theta, ax, az);
    if (!std::isfinite(rs)) return out;
    double rb = bone_radius(y, theta, ax, az);
    if (!std::isfinite(rb)) rb = std::max(0.0, rs - no_bone_depth_mm);
    const V3 dir(std::sin(theta), 0, std::cos(theta));
    const V3 o(ax, y, az);
    const double step = 0.04;
    const int n = std::max(1, int(std::ceil((rs - rb) / step)));
    const double ds = (rs - rb) / n;
    for (int i = 0; i < n; ++i) {
        Tissue t = tissue(o + (rb + (i + 0.5) * ds) * dir);
        if (t == Tissue::Bone) t = Tissue::Other;  // bone fragments between the first bone and the skin
        if (!out.empty() && out.back().tissue == t) out.back().length_mm += ds;
        else out.push_back({t, ds});
    }
    return out;
}

V3 PhantomAnatomy::surface_hit(const V3& from, const V3& dir, double length) const {
    const double step = 0.25;
    double prev = 0;
    for (double t = 0; t <= length; t += step) {
        if (skin(from + t * dir) < 0) {
            double lo = prev, hi = t;
            for (int it = 0; it < 40; ++it) {
                const double mid = 0.5 * (lo + hi);
                (skin(from + mid * dir) < 0 ? hi : lo) = mid;
            }
            return from + 0.5 * (lo + hi) * dir;
        }
        prev = t;
    }
    return V3::Constant(kNaN);
}

Landmarks PhantomAnatomy::landmarks() const {
    Landmarks L;
    const V3 back(0, 0, -1);
    auto front_hit = [&](double x, double y) { return surface_hit(V3(x, y, 200), back); };
    // Mid-line profile extrema.
    auto profile_extreme = [&](double y0, double y1, bool most_anterior) {
        V3 best = front_hit(0, y0);
        for (double y = y0; y <= y1; y += 0.1) {
            const V3 h = front_hit(0, y);
            if (most_anterior ? h.z() > best.z() : h.z() < best.z()) best = h;
        }
        return best;
    };
    L["nose_tip"] = profile_extreme(-45, -28, true);
    L["nasion"] = profile_extreme(-4, 12, false);
    L["subnasale"] = profile_extreme(-56, -46, false);
    L["lip_upper"] = profile_extreme(-66, -56, true);
    L["lip_lower"] = profile_extreme(-80, -69, true);
    L["pogonion"] = profile_extreme(-108, -92, true);
    // Menton: the lowest point of the chin, hit from below.
    V3 menton(0, 1e9, 0);
    for (double z = 50; z <= 90; z += 0.25) {
        const V3 h = surface_hit(V3(0, -200, z), V3(0, 1, 0), 150);
        if (h.allFinite() && h.y() < menton.y() && h.z() > 55) menton = h;
    }
    L["chin"] = menton;
    for (int side = 0; side < 2; ++side) {
        const double sx = side == 0 ? 1 : -1;
        const std::string sfx = side == 0 ? "_l" : "_r";
        L["eye_center" + sfx] = front_hit(sx * kEyeL.x(), kEyeL.y());
        L["eye_inner" + sfx] = front_hit(sx * (kEyeL.x() - 14.5), 0.5);
        L["eye_outer" + sfx] = front_hit(sx * (kEyeL.x() + 14.5), 0.5);
        // The iBUG eye contours on the lid margins |y - 0.5| = 4.5 (1 - u^2), u = (x - 33) / 15,
        // a quarter millimetre onto the lids: corners, then the margins at u = -1/3 and 1/3.
        {
            auto margin = [&](double u, double s) {
                return front_hit(sx * (kEyeL.x() + 15 * u), 0.5 + s * (4.5 * (1 - u * u) + 0.25));
            };
            char name[16];
            auto put = [&](int i, const V3& p) {
                std::snprintf(name, sizeof name, "ibug_%02d", i);
                L[name] = p;
            };
            if (side == 0) {  // subject's left: 42 inner, 43-44 upper, 45 outer, 46-47 lower
                put(42, L["eye_inner_l"]);
                put(43, margin(-1.0 / 3, 1));
                put(44, margin(1.0 / 3, 1));
                put(45, L["eye_outer_l"]);
                put(46, margin(1.0 / 3, -1));
                put(47, margin(-1.0 / 3, -1));
            } else {  // subject's right: 36 outer, 37-38 upper, 39 inner, 40-41 lower
                put(36, L["eye_outer_r"]);
                put(37, margin(1.0 / 3, 1));
                put(38, margin(-1.0 / 3, 1));
                put(39, L["eye_inner_r"]);
                put(40, margin(-1.0 / 3, -1));
                put(41, margin(1.0 / 3, -1));
            }
        }
        L["brow_inner" + sfx] = front_hit(sx * 15, 13.5);
        L["brow_outer" + sfx] = front_hit(sx * 48, 14.5);
        L["mouth_corner" + sfx] = front_hit(sx * 20, -67.5);
        L["tragus" + sfx] = surface_hit(V3(sx * 150, -14, 6), V3(-sx, 0, 0));
        L["tmj" + sfx] = V3(sx * kCondyleL.x(), kCondyleL.y(), kCondyleL.z());
    }
    return L;
}

namespace {

// Deterministic standard normal from a seed and an index (splitmix64 + Box-Muller).
double noise_at(uint64_t seed, uint64_t i) {
    auto mix = [](uint64_t z) {
        z += 0x9e3779b97f4a7c15ull;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    };
    const uint64_t a = mix(seed * 0x100000001b3ull ^ (2 * i)), b = mix(seed * 0x100000001b3ull ^ (2 * i + 1));
    const double u1 = (double(a >> 11) + 0.5) / 9007199254740992.0, u2 = double(b >> 11) / 9007199254740992.0;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

}  // namespace

Phantom make_phantom(const PhantomOptions& o) {
    if (!(o.voxel_mm >= 0.3 && o.voxel_mm <= 5))
        throw Error(ErrorKind::Usage, "phantom: voxel_mm: must be in [0.3, 5] mm (got " + std::to_string(o.voxel_mm) + ")");
    if (!(o.slice_mm >= 0.3 && o.slice_mm <= 6))
        throw Error(ErrorKind::Usage, "phantom: slice_mm: must be in [0.3, 6] mm (got " + std::to_string(o.slice_mm) + ")");
    if (!(o.y_max_mm > o.y_min_mm + 10))
        throw Error(ErrorKind::Usage, "phantom: y_min_mm/y_max_mm: empty extent");
    Phantom ph;
    ph.options = o;
    ph.anatomy = PhantomAnatomy(o.ears);
    const PhantomAnatomy& A = ph.anatomy;
    // Head-frame box: x [-96, 96], z [-122, 128], y [y_min, y_max].
    const double x0 = -96, x1 = 96, z0 = -122, z1 = 128;
    Volume& v = ph.ct;
    v.nx = int(std::floor((x1 - x0) / o.voxel_mm)) + 1;
    v.ny = int(std::floor((z1 - z0) / o.voxel_mm)) + 1;
    v.nz = int(std::floor((o.y_max_mm - o.y_min_mm) / o.slice_mm)) + 1;
    v.spacing_mm = Eigen::Vector3d(o.voxel_mm, o.voxel_mm, o.slice_mm);
    v.direction.setIdentity();
    v.origin_mm = Eigen::Vector3d(x0, -z1, o.y_min_mm);  // LPS: j = 0 is the most anterior row
    v.hu.assign(v.size(), kAirHu);
    v.source = "phantom";
    const double h = o.voxel_mm;
    ph.colour_truth.angle_rad = o.colour_rotation_deg * kPi / 180;
    ph.colour_truth.shift_mm = Eigen::Vector2d(o.colour_shift_x_mm, o.colour_shift_z_mm);
    ph.colour_truth.centre_mm = Eigen::Vector2d(0, 0);
    ColourSlices& cs = ph.colour;
    if (o.colour) {
        cs.pixel_mm = o.voxel_mm;
        cs.x0_mm = x0;
        cs.z0_mm = z1;
        cs.images.assign(size_t(v.nz), Image(v.nx, v.ny, 3));
        cs.y_mm.resize(size_t(v.nz));
    }
    parallel_for(v.nz, o.threads, [&](int k) {
        const double y = o.y_min_mm + k * o.slice_mm;
        for (int j = 0; j < v.ny; ++j) {
            const double z = z1 - j * o.voxel_mm;
            for (int i = 0; i < v.nx; ++i) {
                const double x = x0 + i * o.voxel_mm;
                float value = A.hu(V3(x, y, z), h);
                if (o.noise_hu > 0) value += float(o.noise_hu * noise_at(o.seed, v.index(i, j, k)));
                v.hu[v.index(i, j, k)] = std::round(std::clamp(value, -1024.f, 3071.f));  // int16 CT values
            }
        }
        if (o.colour) {
            cs.y_mm[size_t(k)] = y;
            Image& im = cs.images[size_t(k)];
            for (int r = 0; r < im.height; ++r)
                for (int c = 0; c < im.width; ++c) {
                    const Eigen::Vector2d t = ph.colour_truth.apply(cs.pixel_to_nominal(c, r));
                    A.colour(V3(t.x(), y, t.y()), h, im.at(c, r));
                }
        }
    });
    ph.landmarks = A.landmarks();
    return ph;
}

}  // namespace mimik
