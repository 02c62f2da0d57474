#include "bake/inner_surfaces.hpp"

#include "muscles/template_frame.hpp"
#include "surface/mesh_geometry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace mimik {

const unsigned char kMouthCavityRgb[3] = {58, 22, 26};

namespace {

constexpr unsigned char kScleraRgb[3] = {240, 238, 232};   // as the phantom's sclera (docs/phantom.md)
constexpr unsigned char kSkinToneRgb[3] = {219, 173, 148};  // mimik_render's untextured skin tone
constexpr unsigned char kTeethRgb[3] = {226, 218, 196};     // enamel (a rendering colour)
constexpr unsigned char kTongueRgb[3] = {176, 84, 92};      // tongue mucosa (a rendering colour)
constexpr unsigned char kGumRgb[3] = {196, 112, 118};       // gingiva (a rendering colour)
constexpr unsigned char kTeethGapRgb[3] = {120, 104, 92};   // between two teeth (a rendering colour)

// Dental proportions for the teeth's placement behind the lips (mm; a rendering
// shape scaled by nothing: the teeth are not measured on the head).
constexpr double kIncisorDepthMm = 8.0;    // the upper incisors' labial face behind the lips' contact line
constexpr double kUpperCrownMm = 10.5;     // upper central incisor crown height (Wheeler's Dental Anatomy)
constexpr double kLowerCrownMm = 9.0;      // lower central incisor crown height (the same)
constexpr double kOverbiteMm = 2.0;        // vertical overlap of the incisors in normal occlusion (Proffit)
constexpr double kOverjetMm = 2.5;         // horizontal overlap (the same)
constexpr double kIncisalDisplayMm = 1.0;  // the upper incisal edge below the lips' contact line
constexpr double kIntercanineWidthMm = 34.0;  // adult maxillary intercanine width (Bishara et al. 1997)
constexpr double kCanineDepthMm = 9.0;     // arch depth from the incisors to the canines' line (the same)
constexpr double kGumShare = 0.3;          // of a band's height: the gingiva above (below) the crowns
constexpr double kToothWidthMm = 7.5;      // mean anterior tooth width (8.5 / 6.5 / 7.5 mm: Wheeler's)
// The tongue's tip, a quarter circle turning down from the dorsum's front edge
// (rendering shapes, not measurements): behind the lower incisors at rest, a
// rounder front when shown; past the lips the shown dorsum hangs over the lower
// lip at kTongueDroopDeg below the head's forward axis, so that its upper face
// turns toward a viewer in front (level, it would be seen edge-on).
constexpr int kTongueTipRows = 3;
constexpr double kTongueTipRestMm = 1.5;
constexpr double kTongueTipShownMm = 4.0;
constexpr double kTongueDroopDeg = 30.0;

struct Builder {
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector2d> TC;
    std::vector<Eigen::Vector3i> F;
    std::vector<Eigen::Triplet<double>> follow;
    int add(const Eigen::Vector3d& p, const Eigen::Vector2d& tc) {
        V.push_back(p);
        TC.push_back(tc);
        return int(V.size()) - 1;
    }
    // A triangle facing `toward` (a point on its visible side).
    void tri(int a, int b, int c, const Eigen::Vector3d& toward) {
        const Eigen::Vector3d n = (V[size_t(b)] - V[size_t(a)]).cross(V[size_t(c)] - V[size_t(a)]);
        const Eigen::Vector3d mid = (V[size_t(a)] + V[size_t(b)] + V[size_t(c)]) / 3;
        if (n.dot(toward - mid) < 0) std::swap(b, c);
        F.push_back({a, b, c});
    }
};

// The crown's rims (InnerSurfaces, the crown): the skin's borders round the top
// of the head, each in the order of its edges. The seam's two copies of a node
// count as one (tied across the wrap-around, they border no opening), so the
// borders are the openings', the neck's, the crown's and those of holes of a
// few cells; a crown rim is a loop whose nodes all lie above the highest brow
// landmark and which goes once round the cylinder of the range scan (its
// chart angle u / r_ref turns by 2 pi), ordered counter-clockwise seen from
// above. Each rim node is given as the copies of its position (one, or the
// seam's two).
std::vector<std::vector<std::vector<int>>> crown_rims(const HeadModel& head, const Eigen::Vector3d& up) {
    double brow_top = -std::numeric_limits<double>::infinity();
    for (const auto& [name, p] : head.landmarks)
        if (name.rfind("brow", 0) == 0) brow_top = std::max(brow_top, up.dot(p));
    const Eigen::Index n = head.V.rows();
    if (!std::isfinite(brow_top) || n == 0) return {};
    std::vector<int> rep(static_cast<size_t>(n));
    for (Eigen::Index v = 0; v < n; ++v) rep[size_t(v)] = int(v);
    std::vector<std::vector<int>> copies(static_cast<size_t>(n));
    for (const auto& [a, c] : head.seam) rep[size_t(std::max(a, c))] = std::min(a, c);
    for (Eigen::Index v = 0; v < n; ++v) copies[size_t(rep[size_t(v)])].push_back(int(v));
    std::map<std::pair<int, int>, int> uses;
    for (Eigen::Index f = 0; f < head.F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = rep[size_t(head.F(f, k))], c = rep[size_t(head.F(f, (k + 1) % 3))];
            if (a != c) ++uses[{std::min(a, c), std::max(a, c)}];
        }
    std::vector<std::vector<int>> next(static_cast<size_t>(n));
    for (const auto& [e, count] : uses)
        if (count == 1) {
            next[size_t(e.first)].push_back(e.second);
            next[size_t(e.second)].push_back(e.first);
        }
    std::vector<uint8_t> seen(static_cast<size_t>(n), 0);
    std::vector<std::vector<std::vector<int>>> rims;
    for (Eigen::Index v0 = 0; v0 < n; ++v0) {
        if (seen[size_t(v0)] || next[size_t(v0)].size() != 2) continue;
        std::vector<int> loop = {int(v0)};
        seen[size_t(v0)] = 1;
        int prev = int(v0), cur = next[size_t(v0)][0];
        bool closed = false;
        while (true) {
            if (cur == int(v0)) {
                closed = true;
                break;
            }
            if (seen[size_t(cur)] || next[size_t(cur)].size() != 2) break;  // not a simple loop
            seen[size_t(cur)] = 1;
            loop.push_back(cur);
            const int nxt = next[size_t(cur)][0] == prev ? next[size_t(cur)][1] : next[size_t(cur)][0];
            prev = cur;
            cur = nxt;
        }
        if (!closed || loop.size() < 3) continue;
        bool above = true;
        for (int v : loop) above = above && up.dot(head.V.row(v).transpose()) > brow_top;
        if (!above) continue;
        // It goes once round the cylinder: the chart's angle theta = u / r_ref
        // turns by 2 pi along it (a hole in the scalp turns by none).
        double turn = 0;
        for (size_t k = 0; k < loop.size(); ++k)
            turn += std::remainder((head.UV(loop[(k + 1) % loop.size()], 0) - head.UV(loop[k], 0)) / head.r_ref,
                                   2 * M_PI);
        if (std::abs(std::abs(turn) - 2 * M_PI) > M_PI) continue;
        // Counter-clockwise seen from above, the cap's order: theta turns that
        // way about the cylinder's axis (the rays (sin theta, 0, cos theta)
        // about +y, and up is the head's +y within a tilt).
        if (turn < 0) std::reverse(loop.begin(), loop.end());
        std::vector<std::vector<int>> rim;
        for (int v : loop) rim.push_back(copies[size_t(v)]);
        rims.push_back(rim);
    }
    return rims;
}

}  // namespace

InnerSurfaces inner_surfaces(const HeadModel& head, const TongueShow& show) {
    InnerSurfaces out;
    const SkinCut* mouth = nullptr;
    for (const SkinCut& c : head.cuts)
        if (c.name == "mouth" && c.ends.size() == 2 && !c.pairs.empty()) mouth = &c;
    if (!mouth && head.eyes.empty()) return out;

    // The texture: the head's, or the renderer's skin tone, with two bands below it:
    // the cavity's colour, then the sclera's.
    const bool textured = !head.texture.empty() && head.texture.channels == 3 && head.TC.rows() == head.V.rows();
    // untextured: a skin-tone block wide enough for the teeth's strip (16 teeth across)
    const Image base = textured ? head.texture : Image(256, 4, 3);
    const int H = base.height, W = base.width, band = std::max(2, H / 64);
    // The teeth's strip: gingiva on top (kGumShare of its rows), then enamel with
    // a dark line between neighbouring teeth every kToothWidthMm along the arch.
    const int strip = std::max(12, H / 16), strip0 = H + 2 * band;
    const double texels_per_tooth = std::max(8.0, W / 16.0);
    const double teeth_u_per_mm = texels_per_tooth / kToothWidthMm / W;
    out.texture = Image(W, H + 3 * band + strip, 3);
    for (int y = 0; y < out.texture.height; ++y)
        for (int x = 0; x < W; ++x) {
            uint8_t* px = out.texture.at(x, y);
            const bool in_strip = y >= strip0 && y < strip0 + strip;
            const double f = in_strip ? double(y - strip0) / strip : 0.0;
            const double phase = std::fmod(x - 0.5 * W + 1e6 * texels_per_tooth, texels_per_tooth);
            const unsigned char* rgb = y >= strip0 + strip ? kTongueRgb
                                     : in_strip          ? (f < kGumShare ? kGumRgb
                                                            : phase < 1.5 ? kTeethGapRgb
                                                                          : kTeethRgb)
                                     : y >= H + band     ? kScleraRgb
                                     : y >= H            ? kMouthCavityRgb
                                                         : nullptr;
            for (int c = 0; c < 3; ++c) px[c] = rgb ? rgb[c] : textured ? base.at(x, y)[c] : kSkinToneRgb[c];
        }
    const double scale = double(H) / out.texture.height;
    const Eigen::Vector2d cavity_tc(0.5, (H + 0.5 * band) / out.texture.height);
    const Eigen::Vector2d sclera_tc(0.5, (H + 1.5 * band) / out.texture.height);
    const double teeth_v_gum = (strip0 + 0.5) / out.texture.height;
    const double teeth_v_edge = (strip0 + strip - 0.5) / out.texture.height;
    const Eigen::Vector2d tongue_tc(0.5, (strip0 + strip + 0.5 * band) / out.texture.height);
    out.skin_TC.resize(head.V.rows(), 2);
    for (Eigen::Index i = 0; i < head.V.rows(); ++i)
        out.skin_TC.row(i) = textured ? Eigen::RowVector2d(head.TC(i, 0), head.TC(i, 1) * scale)
                                      : Eigen::RowVector2d(0.5, 0.5 * scale);

    Builder b;
    std::vector<int> on_mandible;
    std::vector<std::pair<int, Eigen::Vector3d>> shown;  // the tongue's vertices' displacement when shown
    if (mouth) {
        const Eigen::Matrix3d axes =
            make_template_frame(head.landmarks, head.source.empty() ? "head model" : head.source).axes;
        const Eigen::Vector3d up = axes.col(1), back = -axes.col(2);
        const Eigen::Vector3d e0 = head.V.row(mouth->ends[0]).transpose(), e1 = head.V.row(mouth->ends[1]).transpose();
        const double D = 0.5 * (e1 - e0).norm(), Hh = D / 4;
        const int M = 8;
        const int c0 = b.add(e0, cavity_tc), c1 = b.add(e1, cavity_tc);
        b.follow.emplace_back(c0, mouth->ends[0], 1.0);
        b.follow.emplace_back(c1, mouth->ends[1], 1.0);
        std::vector<std::vector<int>> ring;
        std::vector<Eigen::Vector3d> centre;
        for (const auto& [u, l] : mouth->pairs) {
            const Eigen::Vector3d P = head.V.row(u).transpose();
            std::vector<int> r;
            for (int j = 0; j <= M; ++j) {
                const double t = double(j) / M;
                const Eigen::Vector3d q = P + D * std::sin(M_PI * t) * back + Hh * std::sin(2 * M_PI * t) * up;
                const int v = b.add(q, cavity_tc);
                const double wu = std::pow(std::cos(0.5 * M_PI * t), 2);
                if (wu > 0) b.follow.emplace_back(v, u, wu);
                if (wu < 1) b.follow.emplace_back(v, l, 1 - wu);
                r.push_back(v);
            }
            ring.push_back(r);
            centre.push_back(P + 0.5 * D * back);
        }
        for (int j = 0; j < M; ++j) {
            b.tri(c0, ring.front()[size_t(j)], ring.front()[size_t(j + 1)], centre.front());
            b.tri(c1, ring.back()[size_t(j)], ring.back()[size_t(j + 1)], centre.back());
        }
        for (size_t k = 0; k + 1 < ring.size(); ++k)
            for (int j = 0; j < M; ++j) {
                const Eigen::Vector3d toward = 0.5 * (centre[k] + centre[k + 1]);
                b.tri(ring[k][size_t(j)], ring[k + 1][size_t(j)], ring[k + 1][size_t(j + 1)], toward);
                b.tri(ring[k][size_t(j)], ring[k + 1][size_t(j + 1)], ring[k][size_t(j + 1)], toward);
            }
        out.pocket_vertices = int(b.V.size());

        // The teeth and the tongue behind the lips: the upper teeth with the
        // skull (still in every field), the lower teeth and the tongue with the
        // mandible (InnerSurfaces::on_mandible: the asset adds the mandible's own
        // motion, bake/to_asset.hpp). Each arch a band of crowns with their
        // gingiva, on a parabola behind the lips' contact line (incisors at its
        // middle, canines kCanineDepthMm further back at half the intercanine
        // width), over the middle 80 % of the mouth (the corners close the
        // pocket); the tongue a sheet in the pocket's lower half behind the
        // lower teeth, at half the pocket's depth below the contact line.
        auto with_mandible = [&](int v) { on_mandible.push_back(v); };
        std::vector<double> s(mouth->pairs.size(), 0.0);
        for (size_t k = 1; k < s.size(); ++k)
            s[k] = s[k - 1] + (head.V.row(mouth->pairs[k].first) - head.V.row(mouth->pairs[k - 1].first)).norm();
        const double total = s.empty() ? 0.0 : s.back();
        std::vector<size_t> span;
        for (size_t k = 0; k < s.size(); ++k)
            if (total > 0 && std::abs(s[k] / total - 0.5) <= 0.4) span.push_back(k);
        if (span.size() >= 2) {
            const Eigen::Vector3d lat = axes.col(0), fwd = axes.col(2);
            const Eigen::Vector3d c = 0.5 * (e0 + e1);
            // the contact line's middle: its front at the mid-line
            const size_t mid = span[span.size() / 2];
            size_t front = mid;
            for (size_t k : span)
                if (std::abs(lat.dot(head.V.row(mouth->pairs[k].first).transpose() - c)) <
                    std::abs(lat.dot(head.V.row(mouth->pairs[front].first).transpose() - c)))
                    front = k;
            const Eigen::Vector3d P0 = head.V.row(mouth->pairs[front].first).transpose();
            const double z0 = fwd.dot(P0 - c), y_edge = up.dot(P0 - c) - kIncisalDisplayMm;
            const double R = std::pow(0.5 * kIntercanineWidthMm, 2) / (2 * kCanineDepthMm);  // the arch's radius
            auto on_arch = [&](double x, double y, double set_back) {
                return Eigen::Vector3d(c + x * lat + y * up + (z0 - set_back - x * x / (2 * R)) * fwd);
            };
            const double gum = 1.0 / (1.0 - kGumShare);  // band height per crown height
            const int first_tooth = int(b.V.size());
            auto band_of = [&](double set_back, double edge, double crown, bool lower) {
                std::vector<int> at_edge, at_gum;
                double arc = 0;
                Eigen::Vector3d last = Eigen::Vector3d::Zero();
                std::vector<double> arcs;
                for (size_t i = 0; i < span.size(); ++i) {
                    const double x = lat.dot(head.V.row(mouth->pairs[span[i]].first).transpose() - c);
                    const Eigen::Vector3d q = on_arch(x, edge, set_back);
                    if (i) arc += (q - last).norm();
                    last = q;
                    arcs.push_back(arc);
                }
                for (size_t i = 0; i < span.size(); ++i) {
                    const double x = lat.dot(head.V.row(mouth->pairs[span[i]].first).transpose() - c);
                    const double u = 0.5 + (arcs[i] - 0.5 * arc) * teeth_u_per_mm;
                    const double g = lower ? edge - gum * crown : edge + gum * crown;
                    at_edge.push_back(b.add(on_arch(x, edge, set_back), Eigen::Vector2d(u, teeth_v_edge)));
                    at_gum.push_back(b.add(on_arch(x, g, set_back), Eigen::Vector2d(u, teeth_v_gum)));
                    if (lower) with_mandible(at_edge.back()), with_mandible(at_gum.back());
                }
                for (size_t k = 0; k + 1 < span.size(); ++k) {
                    const Eigen::Vector3d toward = b.V[size_t(at_edge[k])] + 30.0 * fwd;  // facing the lips
                    b.tri(at_edge[k], at_gum[k], at_gum[k + 1], toward);
                    b.tri(at_edge[k], at_gum[k + 1], at_edge[k + 1], toward);
                }
            };
            band_of(kIncisorDepthMm, y_edge, kUpperCrownMm, false);
            band_of(kIncisorDepthMm + kOverjetMm, y_edge + kOverbiteMm, kLowerCrownMm, true);
            out.teeth_vertices = int(b.V.size()) - first_tooth;
            // the tongue: from behind the lower teeth back to the pocket's back, its
            // tip curled down behind the incisors (kTongueTipRestMm)
            const int first_tongue = int(b.V.size());
            const int rows = 6;
            struct Column {
                double x = 0;                   // across the head (lat)
                std::vector<int> dorsum, tip;   // front to back; the tip's curl, top to bottom
                std::vector<double> s;          // the dorsum's arc length from its front (mm)
            };
            std::vector<Column> columns;
            auto curl = [&](const Eigen::Vector3d& q0, const Eigen::Vector3d& along, double radius, int k) {
                // on a quarter circle from q0, leaving along `along` (in the head's
                // mid-plane) and turning down
                const double theta = 0.5 * M_PI * k / kTongueTipRows;
                const Eigen::Vector3d t = along.normalized();
                const Eigen::Vector3d down = (t.dot(up) * t - up).normalized();
                return Eigen::Vector3d(q0 + radius * (std::sin(theta) * t + (1 - std::cos(theta)) * down));
            };
            for (size_t k : span) {
                const Eigen::Vector3d P = head.V.row(mouth->pairs[k].first).transpose();
                const double x = lat.dot(P - c);
                const double behind = z0 - fwd.dot(P - c) + kIncisorDepthMm + kOverjetMm + 2.0 + x * x / (2 * R);
                if (behind >= 0.9 * D) continue;
                const double t0 = 1.0 - std::asin(behind / D) / M_PI;
                Column col;
                col.x = x;
                for (int j = 0; j <= rows; ++j) {
                    const double t = t0 + (0.5 - t0) * j / rows;
                    const Eigen::Vector3d q = P + D * std::sin(M_PI * t) * back + 0.5 * Hh * std::sin(2 * M_PI * t) * up;
                    col.s.push_back(j ? col.s.back() + (q - b.V[size_t(col.dorsum.back())]).norm() : 0.0);
                    col.dorsum.push_back(b.add(q, tongue_tc));
                    with_mandible(col.dorsum.back());
                }
                const Eigen::Vector3d q0 = b.V[size_t(col.dorsum[0])], q1 = b.V[size_t(col.dorsum[1])];
                for (int k2 = 1; k2 <= kTongueTipRows; ++k2) {
                    col.tip.push_back(b.add(curl(q0, q0 - q1, kTongueTipRestMm, k2), tongue_tc));
                    with_mandible(col.tip.back());
                }
                columns.push_back(col);
            }
            for (size_t k = 0; k + 1 < columns.size(); ++k) {
                // one strip from the curl's lower end over the tip to the root
                std::vector<int> a(columns[k].tip.rbegin(), columns[k].tip.rend()),
                    n(columns[k + 1].tip.rbegin(), columns[k + 1].tip.rend());
                a.insert(a.end(), columns[k].dorsum.begin(), columns[k].dorsum.end());
                n.insert(n.end(), columns[k + 1].dorsum.begin(), columns[k + 1].dorsum.end());
                for (size_t j = 0; j + 1 < a.size(); ++j) {
                    // seen from above on the dorsum, from the front on the tip
                    const Eigen::Vector3d toward =
                        b.V[size_t(a[j])] + 30.0 * (j < size_t(kTongueTipRows) ? Eigen::Vector3d(up + fwd) : up);
                    b.tri(a[j], n[j], n[j + 1], toward);
                    b.tri(a[j], n[j + 1], a[j + 1], toward);
                }
            }
            // The tongue shown (AU 19): its foremost point out past the contact
            // line by out_mm at the mid-line, the tip rounded over the tongue's
            // width (a half circle); the dorsum raised to lift_mm above the lower
            // incisal edge and level up to the lips, past them hanging over the
            // lower lip (kTongueDroopDeg); the root (the last row) keeps its
            // depth, the dorsum between stretches evenly.
            if (show.out_mm > 0 && !columns.empty()) {
                double w = 0;
                for (const Column& col : columns) w = std::max(w, std::abs(col.x));
                w += 1.0;  // the outer columns' tips stay just inside the circle
                const double lower_edge = y_edge + kOverbiteMm, lift = lower_edge + show.lift_mm;
                const double droop = std::tan(kTongueDroopDeg * M_PI / 180);
                auto zf = [&](const Eigen::Vector3d& q) { return fwd.dot(q - c); };
                auto yf = [&](const Eigen::Vector3d& q) { return up.dot(q - c); };
                for (const Column& col : columns) {
                    const Eigen::Vector3d front = b.V[size_t(col.dorsum.front())], root = b.V[size_t(col.dorsum.back())];
                    const double z_root = zf(root), z_front = zf(front);
                    const double z_tip =
                        std::max(z_front, z0 + show.out_mm - w + std::sqrt(std::max(0.0, w * w - col.x * col.x)));
                    auto height = [&](double z) { return z <= z0 ? lift : lift - droop * (z - z0); };
                    // the dorsum with its front edge at z_edge, stretched evenly to the root, and its curl
                    auto place = [&](double z_edge, std::vector<Eigen::Vector3d>& target) {
                        target.clear();
                        const double L = col.s.back();
                        for (size_t j = 0; j < col.dorsum.size(); ++j) {
                            const double z = z_edge + (z_root - z_edge) * col.s[j] / L;
                            const Eigen::Vector3d q = b.V[size_t(col.dorsum[j])];
                            target.push_back(q + (z - zf(q)) * fwd + (height(z) - yf(q)) * up);
                        }
                        for (int k2 = 1; k2 <= kTongueTipRows; ++k2)
                            target.push_back(curl(target[0], target[0] - target[1], kTongueTipShownMm, k2));
                    };
                    // the foremost point (on the curl, ahead of the dorsum's edge) at z_tip
                    std::vector<Eigen::Vector3d> target;
                    place(z_tip, target);
                    double ahead = -1e9;
                    for (const Eigen::Vector3d& q : target) ahead = std::max(ahead, zf(q));
                    place(z_tip - (ahead - zf(target[0])), target);
                    for (size_t j = 0; j < col.dorsum.size(); ++j)
                        shown.emplace_back(col.dorsum[j], target[j] - b.V[size_t(col.dorsum[j])]);
                    for (int k2 = 1; k2 <= kTongueTipRows; ++k2) {
                        const int v = col.tip[size_t(k2 - 1)];
                        shown.emplace_back(v, target[col.dorsum.size() + size_t(k2 - 1)] - b.V[size_t(v)]);
                    }
                }
            }
            out.tongue_vertices = int(b.V.size()) - first_tongue;
        }
    }
    for (const LidOpening& eye : head.eyes) {
        if (!(eye.eyeball_radius_mm > 0)) continue;
        const Eigen::Vector3d c = eye.eyeball_centre;
        Eigen::Vector3d mid = Eigen::Vector3d::Zero();
        for (int v : eye.upper) mid += head.V.row(v).transpose();
        for (int v : eye.lower) mid += head.V.row(v).transpose();
        mid /= double(eye.upper.size() + eye.lower.size());
        const Eigen::Vector3d a = (mid - c).normalized();
        double reach = 0;
        for (const std::vector<int>* m : {&eye.upper, &eye.lower})
            for (int v : *m) reach = std::max(reach, std::acos(std::clamp(a.dot((head.V.row(v).transpose() - c).normalized()), -1.0, 1.0)));
        reach = std::min(reach + 20 * M_PI / 180, M_PI / 2);
        // Past the globe's silhouette the canthi still open onto the orbit: a skirt
        // (conjunctiva) flares from the equator, backward, to beyond the farthest
        // margin node off the axis, so no view through the opening sees through the head.
        double spread = eye.eyeball_radius_mm;
        for (const std::vector<int>* m : {&eye.upper, &eye.lower})
            for (int v : *m) {
                const Eigen::Vector3d d = head.V.row(v).transpose() - c;
                spread = std::max(spread, (d - d.dot(a) * a).norm());
            }
        const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
        const int rings = 10, skirt = 3, segments = 24;
        auto tc_of = [&](const Eigen::Vector3d& p) {
            if (!textured || head.texture_map.rows == 0) return sclera_tc;
            const Eigen::Vector2d t = head.texture_map.at(p);
            return Eigen::Vector2d(t.x(), t.y() * scale);
        };
        const Eigen::Vector3d apex = c + eye.eyeball_radius_mm * a;
        const int top = b.add(apex, tc_of(apex));
        std::vector<int> prev;
        for (int i = 1; i <= rings + skirt; ++i) {
            std::vector<int> r;
            for (int s = 0; s < segments; ++s) {
                const double psi = 2 * M_PI * s / segments;
                const Eigen::Vector3d across = std::cos(psi) * e1 + std::sin(psi) * e2;
                Eigen::Vector3d p;
                if (i <= rings) {
                    const double phi = reach * i / rings;
                    p = c + eye.eyeball_radius_mm * (std::cos(phi) * a + std::sin(phi) * across);
                } else {
                    // From the last ring out to 1.25 x the spread, 0.5 radius behind the centre.
                    const double k = double(i - rings) / skirt;
                    const double phi = reach;
                    const Eigen::Vector3d from = c + eye.eyeball_radius_mm * (std::cos(phi) * a + std::sin(phi) * across);
                    const Eigen::Vector3d to = c - 0.5 * eye.eyeball_radius_mm * a + 1.25 * spread * across;
                    p = (1 - k) * from + k * to;
                }
                r.push_back(b.add(p, tc_of(p)));
            }
            for (int s = 0; s < segments; ++s) {
                const int s1 = (s + 1) % segments;
                const Eigen::Vector3d outside = c + 2 * eye.eyeball_radius_mm * a;
                if (i == 1) {
                    b.tri(top, r[size_t(s)], r[size_t(s1)], outside);
                } else {
                    // Facing away from the centre on the globe, forward on the skirt.
                    const Eigen::Vector3d q = b.V[size_t(r[size_t(s)])];
                    const Eigen::Vector3d toward = i <= rings ? Eigen::Vector3d(c + 2 * (q - c)) : Eigen::Vector3d(q + eye.eyeball_radius_mm * a);
                    b.tri(prev[size_t(s)], r[size_t(s)], r[size_t(s1)], toward);
                    b.tri(prev[size_t(s)], r[size_t(s1)], prev[size_t(s1)], toward);
                }
            }
            prev = r;
        }
        // The fornix: the opening's own border (both margins, canthus to
        // canthus) joined to the globe along each margin node's line to the
        // centre, so the border, the band and the cap close the opening: no view
        // through it passes beside the globe into the head, however oblique
        // (the skirt alone left the lateral canthus of the ICT head's wide eye
        // hole open from 35 degrees aside). Both ends of a band segment move
        // with its margin node, so the band slides over the globe with the lid
        // and never folds over (held on the globe, the closing lid turned 35 of
        // its triangles over on the phantom; moved along, its deep end passes
        // under the globe and the lid). Textured as the cap is on a scanned head
        // (the rays there saw the eye); without a texture it has the cavity's
        // colour, the shadowed socket, not the sclera's (a white band read as a
        // rim around the globe).
        std::vector<int> border = eye.upper;
        for (size_t k = eye.lower.size() - 1; k-- > 1;) border.push_back(eye.lower[k]);
        if (border.size() >= 3) {
            std::vector<int> rim, deep;
            const bool scanned = textured && head.texture_map.rows != 0;
            for (int v : border) {
                const Eigen::Vector3d p = head.V.row(v).transpose();
                const Eigen::Vector3d q = c + eye.eyeball_radius_mm * (p - c).normalized();
                rim.push_back(b.add(p, scanned ? tc_of(p) : cavity_tc));
                b.follow.emplace_back(rim.back(), v, 1.0);
                deep.push_back(b.add(q, scanned ? tc_of(q) : cavity_tc));
                b.follow.emplace_back(deep.back(), v, 1.0);
            }
            // facing the viewer who looks into the opening: toward its axis, in front
            const Eigen::Vector3d front = c + 3 * eye.eyeball_radius_mm * a;
            for (size_t k = 0; k < border.size(); ++k) {
                const size_t k1 = (k + 1) % border.size();
                b.tri(rim[k], deep[k], deep[k1], front);
                b.tri(rim[k], deep[k1], rim[k1], front);
            }
        }
    }
    out.eyeball_vertices = int(b.V.size()) - out.pocket_vertices - out.teeth_vertices - out.tongue_vertices;

    // A cap over each of crown_rims: a spherical cap meeting the scalp along
    // the rim with the scalp's own slope. With alpha the mean angle of the
    // skin's tangent at the rim above the horizontal (rising toward the axis,
    // from the rim nodes' normals) and a the rim's mean distance from the up
    // axis through its centroid c, the cap of a sphere through a circle of
    // radius a with that slope there rises h = a tan(alpha / 2) above c. Rim
    // node k (a_k off the axis at the angle phi_k, z_k above c) goes to the
    // pole along
    //   x(t) = c + r(t) (cos phi(t) e1 + sin phi(t) e2) + (z_k + (h - z_k) f(t)) up,
    //   r(t) = a_k(t) sin(alpha (1 - t)) / sin(alpha),
    //   phi(0) = phi_k, phi(t > 0) = psi_k,
    //   f(t) = (cos(alpha (1 - t)) - cos alpha) / (1 - cos alpha),    t in [0, 1],
    // psi_k the rim's own angles made increasing: each step back along the rim
    // (a rim on the back's last, grazing row zigzags by a degree or two) counts
    // forward, and the whole is scaled to one turn. Where the rim turns one way
    // psi_k = phi_k up to that scale; the rings inside the rim are then its
    // shape scaled toward the pole without the zigzag's folds. a_k(t) is a_k
    // smoothed along the ring once per ring inward (weights 1 2 1, a step of
    // the heat equation), so that a notch in the rim (a few nodes that reach
    // in or out) fades on its way to the pole instead of a fan of slivers that
    // meet there. Rings about one rim edge apart, each keeping every s-th rim
    // node (below). A vertex at t moves as 1 - t of its rim node plus t
    // of the rim's mean (on every head so far the rim lies on the rigid back,
    // which no field moves) and takes its rim node's texture coordinates (the
    // scalp's colour drawn to the pole); where the rim crosses the cylinder's
    // seam each side takes the seam copy on its side.
    {
        const Eigen::Vector3d up =
            make_template_frame(head.landmarks, head.source.empty() ? "head model" : head.source).axes.col(1);
        const std::vector<std::vector<std::vector<int>>> rims = crown_rims(head, up);
        const Eigen::MatrixXd N = rims.empty() ? Eigen::MatrixXd() : vertex_normals(head.V, head.F);
        const int first = int(b.V.size());
        for (const std::vector<std::vector<int>>& rim : rims) {
            const size_t m = rim.size();
            Eigen::Vector3d c = Eigen::Vector3d::Zero();
            for (const std::vector<int>& r : rim) c += head.V.row(r[0]).transpose();
            c /= double(m);
            const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
            double a = 0, alpha = 0, length = 0;
            std::vector<double> ak(m), zk(m), phik(m);
            for (size_t k = 0; k < m; ++k) {
                const Eigen::Vector3d d = head.V.row(rim[k][0]).transpose() - c;
                zk[k] = d.dot(up);
                ak[k] = std::hypot(d.dot(e1), d.dot(e2));
                phik[k] = std::atan2(d.dot(e2), d.dot(e1));
                if (k) phik[k] = phik[k - 1] + std::remainder(phik[k] - phik[k - 1], 2 * M_PI);  // unwrapped
                Eigen::Vector3d nk = Eigen::Vector3d::Zero();
                for (int v : rim[k]) nk += N.row(v).transpose();
                const Eigen::Vector3d radial = (d - zk[k] * up).normalized();
                alpha += 0.5 * M_PI - std::atan2(nk.dot(up), nk.dot(radial));
                a += ak[k];
                length += (head.V.row(rim[(k + 1) % m][0]) - head.V.row(rim[k][0])).norm();
            }
            a /= double(m);
            alpha /= double(m);
            // psi_k: the rim's angle with its steps back turned forward, scaled
            // to one turn and shifted to the rim's mean angle.
            std::vector<double> swept(m, 0.0);
            for (size_t k = 1; k < m; ++k) swept[k] = swept[k - 1] + std::abs(phik[k] - phik[k - 1]);
            const double turn =
                swept[m - 1] + std::abs(std::remainder(phik[0] - phik[m - 1], 2 * M_PI));
            std::vector<double> psi(m);
            double shift = 0;
            for (size_t k = 0; k < m; ++k) shift += phik[k] - 2 * M_PI * swept[k] / turn;
            shift /= double(m);
            for (size_t k = 0; k < m; ++k) psi[k] = shift + 2 * M_PI * swept[k] / turn;
            if (!(alpha > 0 && alpha < 0.5 * M_PI && a > 0 && length > 0 && turn > 0)) continue;
            const double h = a * std::tan(0.5 * alpha), R = a / std::sin(alpha);
            const int rings = std::max(2, int(std::ceil(R * alpha / (length / double(m)))));
            {
                const Eigen::Vector3d pole = c + h * up;
                // ring_a[j][k]: ring j's distance of node k from the axis before the
                // profile's shrink, the rim's a_k smoothed once per ring (1 2 1).
                std::vector<std::vector<double>> ring_a(size_t(rings) + 1, ak);
                for (int j = 1; j <= rings; ++j)
                    for (size_t k = 0; k < m; ++k)
                        ring_a[size_t(j)][k] = 0.25 * (ring_a[size_t(j) - 1][(k + m - 1) % m] +
                                                       2 * ring_a[size_t(j) - 1][k] + ring_a[size_t(j) - 1][(k + 1) % m]);
                auto point = [&](size_t k, int j) {
                    const double t = double(j) / rings;
                    const double r = ring_a[size_t(j)][k] * std::sin(alpha * (1 - t)) / std::sin(alpha);
                    const double phi = t > 0 ? psi[k] : phik[k];
                    const double f = (std::cos(alpha * (1 - t)) - std::cos(alpha)) / (1 - std::cos(alpha));
                    return Eigen::Vector3d(c + r * (std::cos(phi) * e1 + std::sin(phi) * e2) + (zk[k] + (h - zk[k]) * f) * up);
                };
                // The copy of rim node k whose texture lies on the side of rim node k2.
                auto copy_toward = [&](size_t k, size_t k2) {
                    int bestv = rim[k][0];
                    for (int v : rim[k])
                        if (std::abs(out.skin_TC(v, 0) - out.skin_TC(rim[k2][0], 0)) <
                            std::abs(out.skin_TC(bestv, 0) - out.skin_TC(rim[k2][0], 0)))
                            bestv = v;
                    return bestv;
                };
                std::map<std::pair<int, int>, int> made;  // (ring, rim copy) -> vertex
                auto vertex = [&](int j, size_t k, int copy) {
                    const auto key = std::make_pair(j, copy);
                    const auto it = made.find(key);
                    if (it != made.end()) return it->second;
                    const double t = double(j) / rings;
                    const Eigen::Vector3d at = j == 0       ? Eigen::Vector3d(head.V.row(copy).transpose())  // the rim node
                                               : j == rings ? pole
                                                            : point(k, j);
                    const int v = b.add(at, out.skin_TC.row(copy).transpose());
                    if (t < 1) b.follow.emplace_back(v, rim[k][0], 1 - t);
                    if (t > 0)
                        for (const std::vector<int>& r : rim) b.follow.emplace_back(v, r[0], t / double(m));
                    made[key] = v;
                    return v;
                };
                // Ring j keeps every s_j-th rim node, s_j the largest power of two
                // up to the ring's shrink a / a(t) (at least three nodes), so
                // that its triangles stay as wide as the rim's edges instead of
                // narrowing to slivers at the pole; the rings' nodes nest.
                std::vector<std::vector<size_t>> kept(static_cast<size_t>(rings));
                for (int jr = 0; jr < rings; ++jr) {
                    const double shrink = std::sin(alpha) / std::sin(alpha * (1 - double(jr) / rings));
                    size_t step = 1;
                    while (2 * step <= shrink && m / (2 * step) >= 3) step *= 2;
                    for (size_t k = 0; k < m; k += step) kept[size_t(jr)].push_back(k);
                }
                // A triangle of ring nodes (ring, rim index), each taking the copy
                // of its rim node whose texture lies nearest the first's. The
                // corners are given counter-clockwise seen from above (the rim's
                // order, inward), so the cap faces out and walks each rim edge
                // the other way from the skin below it, however steep a notch
                // in the rim stands.
                auto triangle = [&](std::array<std::pair<int, size_t>, 3> corner, size_t toward) {
                    const double u = out.skin_TC(copy_toward(corner[0].second, toward), 0);
                    std::array<int, 3> v{};
                    for (size_t q = 0; q < 3; ++q) {
                        int best = rim[corner[q].second][0];
                        for (int c2 : rim[corner[q].second])
                            if (std::abs(out.skin_TC(c2, 0) - u) < std::abs(out.skin_TC(best, 0) - u)) best = c2;
                        v[q] = vertex(corner[q].first, corner[q].second, best);
                    }
                    b.F.push_back({v[0], v[1], v[2]});
                };
                for (int jr = 0; jr < rings; ++jr) {
                    const std::vector<size_t>& A = kept[size_t(jr)];
                    if (jr + 1 == rings) {
                        for (size_t q = 0; q < A.size(); ++q) {
                            const size_t a0 = A[q], a1 = A[(q + 1) % A.size()];
                            triangle({{{jr, a0}, {jr, a1}, {rings, a0}}}, a1);
                        }
                        continue;
                    }
                    // The strip to the next ring (whose nodes are some of these),
                    // stitched by the shorter diagonal: from a_i and b_q, either
                    // (a_i, a_i+1, b_q) or (a_i, b_q+1, b_q), whichever new edge
                    // is shorter, once round.
                    const std::vector<size_t>& B = kept[size_t(jr) + 1];
                    auto pos = [&](int ring, size_t k) {
                        return ring == 0 ? Eigen::Vector3d(head.V.row(rim[k][0]).transpose()) : point(k, ring);
                    };
                    size_t qa = 0, qb = 0;  // A[0] = B[0] = rim node 0
                    while (qa < A.size() || qb < B.size()) {
                        const size_t a0 = A[qa % A.size()], a1 = A[(qa + 1) % A.size()];
                        const size_t b0 = B[qb % B.size()], b1 = B[(qb + 1) % B.size()];
                        const bool advance_a =
                            qb == B.size() ||
                            (qa < A.size() && (pos(jr, a1) - pos(jr + 1, b0)).squaredNorm() <=
                                                  (pos(jr, a0) - pos(jr + 1, b1)).squaredNorm());
                        if (advance_a) {
                            triangle({{{jr, a0}, {jr, a1}, {jr + 1, b0}}}, a1);
                            ++qa;
                        } else {
                            triangle({{{jr, a0}, {jr + 1, b1}, {jr + 1, b0}}}, b1);
                            ++qb;
                        }
                    }
                }
            }
        }
        out.crown_vertices = int(b.V.size()) - first;
    }
    out.V.resize(Eigen::Index(b.V.size()), 3);
    out.TC.resize(Eigen::Index(b.V.size()), 2);
    for (size_t i = 0; i < b.V.size(); ++i) {
        out.V.row(Eigen::Index(i)) = b.V[i].transpose();
        out.TC.row(Eigen::Index(i)) = b.TC[i].transpose();
    }
    out.F.resize(Eigen::Index(b.F.size()), 3);
    for (size_t i = 0; i < b.F.size(); ++i) out.F.row(Eigen::Index(i)) = b.F[i].transpose();
    out.follow.resize(Eigen::Index(b.V.size()), head.V.rows());
    out.follow.setFromTriplets(b.follow.begin(), b.follow.end());
    out.on_mandible.assign(b.V.size(), 0);
    for (int v : on_mandible) out.on_mandible[size_t(v)] = 1;
    if (!shown.empty()) {
        out.tongue_out = Eigen::MatrixXd::Zero(Eigen::Index(b.V.size()), 3);
        for (const auto& [v, d] : shown) out.tongue_out.row(v) = d.transpose();
    }
    return out;
}

}  // namespace mimik
