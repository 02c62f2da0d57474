#include "surface/range_grid.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace mimik {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double wrap_angle(double a) {
    a = std::fmod(a + kPi, 2 * kPi);
    if (a <= 0) a += 2 * kPi;
    return a - kPi;  // (-pi, pi]
}

int find_root(std::vector<int>& parent, int i) {
    while (parent[size_t(i)] != i) {
        parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
        i = parent[size_t(i)];
    }
    return i;
}

bool skin_ray(const RangeImage& range, const std::vector<uint8_t>& left_out, int row, int col) {
    const double s = range.skin_radius(row, col);
    return std::isfinite(s) && s > 0 && !left_out[size_t(row) * range.cols + col];
}

int trim_neck_border(const RangeImage& range, std::vector<uint8_t>& left_out) {
    if (!range.landmarks.count("chin") || range.rows < 2 || range.cols < 2) return 0;
    const int R = range.rows, C = range.cols;
    const int chin = std::min(R - 1, int(std::floor((range.landmarks.at("chin").y() - range.y0) / range.dy)));
    if (chin <= 0) return 0;
    const bool wrap = covers_full_circle(range);
    // Each column's lowest skin ray, where it lies below the chin.
    std::vector<int> bottom(size_t(C), -1);
    for (int c = 0; c < C; ++c)
        for (int r = 0; r < chin; ++r)
            if (skin_ray(range, left_out, r, c)) {
                bottom[size_t(c)] = r;
                break;
            }
    // A neck whole all round (a full circle with skin below the chin in every
    // column) is cut level, at the lowest row where the tube is complete.
    // Otherwise the least raise of the border that steps by at most one row from
    // column to column: e(c) = max over c' of bottom(c') - |c - c'| (two
    // sweeps). Never above the chin.
    std::vector<int> e(bottom);
    if (wrap && std::find(bottom.begin(), bottom.end(), -1) == bottom.end())
        std::fill(e.begin(), e.end(), *std::max_element(bottom.begin(), bottom.end()));
    auto relax = [&](int c, int from) {
        if (e[size_t(from)] >= 0) e[size_t(c)] = std::max(e[size_t(c)], e[size_t(from)] - 1);
    };
    for (int pass = 0; pass < (wrap ? 2 : 1); ++pass) {
        for (int c = 1; c < C; ++c) relax(c, c - 1);
        if (wrap) relax(0, C - 1);
        for (int c = C - 2; c >= 0; --c) relax(c, c + 1);
        if (wrap) relax(C - 1, 0);
    }
    int trimmed = 0;
    for (int c = 0; c < C; ++c) {
        if (bottom[size_t(c)] < 0) continue;  // no skin below the chin: nothing to trim
        const int top = std::min(e[size_t(c)], chin);
        for (int r = bottom[size_t(c)]; r < top; ++r)
            if (skin_ray(range, left_out, r, c)) {
                left_out[size_t(r) * C + c] = 1;
                ++trimmed;
            }
    }
    return trimmed;
}

int trim_crown(const RangeImage& range, std::vector<uint8_t>& left_out) {
    if (!covers_full_circle(range)) return 0;
    const int R = range.rows, C = range.cols;
    int top = -1;
    for (int r = R - 1; r >= 0 && top < 0; --r) {
        bool whole = true;
        for (int c = 0; c < C && whole; ++c) whole = skin_ray(range, left_out, r, c);
        if (whole) top = r;
    }
    if (top < 0) return 0;
    int trimmed = 0;
    for (int r = top + 1; r < R; ++r)
        for (int c = 0; c < C; ++c)
            if (skin_ray(range, left_out, r, c)) {
                left_out[size_t(r) * C + c] = 1;
                ++trimmed;
            }
    return trimmed;
}

FaceGrid face_grid(const RangeImage& range, const RegularMeshOptions& options) {
    if (!(options.theta_max_deg > options.theta_min_deg))
        fail_input("head model options", "theta_min_deg/theta_max_deg", "empty angular range",
                   std::to_string(options.theta_min_deg) + " .. " + std::to_string(options.theta_max_deg));
    FaceGrid g;
    g.full = covers_full_circle(range) && options.theta_max_deg - options.theta_min_deg >= 360 - 1e-9;

    // Selected columns in order of increasing angle: (column, theta in radians).
    std::vector<std::pair<int, double>>& sel = g.sel;
    if (g.full) {
        for (int c = 0; c < range.cols; ++c) sel.push_back({c, range.theta0 + c * range.dtheta});
        sel.push_back({0, range.theta0 + range.cols * range.dtheta});  // seam copy of column 0
    } else {
        const double lo = options.theta_min_deg * kPi / 180, hi = options.theta_max_deg * kPi / 180;
        for (int c = 0; c < range.cols; ++c) {
            const double th = wrap_angle(range.theta0 + c * range.dtheta);
            if (th >= lo - 1e-12 && th <= hi + 1e-12) sel.push_back({c, th});
        }
        std::sort(sel.begin(), sel.end(), [](auto& a, auto& b) { return a.second < b.second; });
    }
    const int J = int(sel.size());
    if (J < 2)
        fail_input("RangeImage", "theta0/dtheta", "fewer than 2 columns in the angular range",
                   std::to_string(options.theta_min_deg) + " .. " + std::to_string(options.theta_max_deg) + " deg");

    const int R = range.rows;
    g.rows = R;
    // Rays inside an opening are not skin.
    g.left_out.assign(size_t(R) * range.cols, 0);
    for (size_t i = 0; i < options.openings.size(); ++i) {
        const GridOpening& o = options.openings[i];
        if (o.upper.size() != o.lower.size() || o.upper.size() < 3)
            fail_input("regular mesh options", "openings[" + std::to_string(i) + "] (" + o.name + ")",
                       "needs upper and lower rows of the same count >= 3");
        for (size_t k = 0; k < o.upper.size(); ++k) {
            const int col = ((o.first_col + int(k)) % range.cols + range.cols) % range.cols;
            for (int r = 0; r < R; ++r)
                if (r > o.lower[k] && r < o.upper[k]) g.left_out[size_t(r) * range.cols + col] = 1;
        }
    }
    g.neck_trimmed = trim_neck_border(range, g.left_out);
    g.crown_trimmed = trim_crown(range, g.left_out);
    auto valid = [&](int r, int j) { return skin_ray(range, g.left_out, r, sel[size_t(j)].first); };
    // A cell (r, j) spans rows r, r+1 and selected columns j, j+1 (adjacent angles).
    g.cell.assign(size_t(R - 1) * (J - 1), 0);
    auto C = [&](int r, int j) -> uint8_t& { return g.cell[size_t(r) * (J - 1) + j]; };
    for (int j = 0; j + 1 < J; ++j) {
        if (std::abs(sel[size_t(j) + 1].second - sel[size_t(j)].second - range.dtheta) > 0.25 * range.dtheta) continue;
        for (int r = 0; r + 1 < R; ++r)
            C(r, j) = valid(r, j) && valid(r + 1, j) && valid(r, j + 1) && valid(r + 1, j + 1);
    }
    // Remove bow ties: a grid point whose two diagonal cells are present but not the other two.
    for (bool changed = true; changed;) {
        changed = false;
        for (int r = 1; r + 1 < R; ++r)
            for (int j = 1; j + 1 < J; ++j) {
                const bool a = C(r - 1, j - 1), b = C(r - 1, j), c = C(r, j - 1), d = C(r, j);
                if ((a && d && !b && !c)) { C(r, j) = 0; changed = true; }
                if ((b && c && !a && !d)) { C(r, j - 1) = 0; changed = true; }
            }
    }
    // Keep the largest edge-connected piece (the seam joins the first and last cell columns).
    const int ncell = (R - 1) * (J - 1);
    std::vector<int> parent(static_cast<size_t>(ncell));
    std::iota(parent.begin(), parent.end(), 0);
    auto join = [&](int a, int b) { parent[size_t(find_root(parent, a))] = find_root(parent, b); };
    for (int r = 0; r + 1 < R; ++r)
        for (int j = 0; j + 1 < J; ++j) {
            if (!C(r, j)) continue;
            const int id = r * (J - 1) + j;
            if (j + 2 < J && C(r, j + 1)) join(id, id + 1);
            if (r + 2 < R && C(r + 1, j)) join(id, id + (J - 1));
            if (g.full && j == 0 && C(r, J - 2)) join(id, r * (J - 1) + J - 2);
        }
    std::vector<int> count(size_t(ncell), 0);
    for (int i = 0; i < ncell; ++i)
        if (g.cell[size_t(i)]) ++count[size_t(find_root(parent, i))];
    const int best = int(std::max_element(count.begin(), count.end()) - count.begin());
    if (count[size_t(best)] == 0)
        fail_input("RangeImage", "skin_radius", "no grid cell with four valid rays in the angular range",
                   std::to_string(options.theta_min_deg) + " .. " + std::to_string(options.theta_max_deg) + " deg");
    for (int i = 0; i < ncell; ++i)
        if (g.cell[size_t(i)] && find_root(parent, i) != best) g.cell[size_t(i)] = 0;
    g.kept = count[size_t(best)];
    return g;
}

}  // namespace mimik
