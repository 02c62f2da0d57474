#include "surface/regular_mesh.hpp"

#include "core/error.hpp"
#include "surface/range_grid.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <sstream>

namespace mimik {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string dims(Eigen::Index r, Eigen::Index c) {
    std::ostringstream s;
    s << r << " x " << c;
    return s.str();
}

// The whole border of each opening as its two margins. Per column the grid
// gives one node above and one below the hole, but where the hole's height
// changes from one column to the next the border steps through the nodes
// between (the stair of the ray grid), and those belong to no margin: the lids'
// motions, which move the margins, left them behind as spikes. Here each
// margin becomes the arc of the hole's boundary loop from its first node to its
// last that passes its middle node, so every step node is on one of them. A
// border that is not one simple loop through both ends keeps its per-column
// margins.
void complete_margins(SurfaceMesh& mesh) {
    if (mesh.eyes.empty()) return;
    // boundary edges: used by one triangle
    std::map<std::pair<int, int>, int> uses;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    std::map<int, std::vector<int>> next;  // boundary neighbours
    for (const auto& [e, n] : uses)
        if (n == 1) {
            next[e.first].push_back(e.second);
            next[e.second].push_back(e.first);
        }
    auto on_loop = [&](int v) {
        auto it = next.find(v);
        return it != next.end() && it->second.size() == 2;
    };
    for (LidOpening& eye : mesh.eyes) {
        // A margin's ends may lie off the hole (a canthus where the margins meet
        // at a node beyond the hole's last ray): its part on the border runs from
        // its first node on the loop to its last.
        auto span = [&](const std::vector<int>& m, size_t& first, size_t& last) {
            first = 0;
            while (first < m.size() && !on_loop(m[first])) ++first;
            last = m.size();
            while (last > first && !on_loop(m[last - 1])) --last;
            if (last == first) return false;
            --last;
            for (size_t k = first; k <= last; ++k)
                if (!on_loop(m[k])) return false;
            return last > first;
        };
        size_t u0, u1, l0, l1;
        if (!span(eye.upper, u0, u1) || !span(eye.lower, l0, l1)) continue;
        // the loop through the upper margin
        const int a = eye.upper[u0];
        std::vector<int> loop{a};
        bool simple = true;
        int prev = a, cur = next[a][0];
        while (cur != a && simple && loop.size() <= next.size()) {
            if (!on_loop(cur)) {
                simple = false;
                break;
            }
            loop.push_back(cur);
            const std::vector<int>& n = next[cur];
            const int nxt = n[0] == prev ? n[1] : n[0];
            prev = cur;
            cur = nxt;
        }
        if (!simple || cur != a) continue;
        const int n = int(loop.size());
        auto index = [&](int v) { return int(std::find(loop.begin(), loop.end(), v) - loop.begin()); };
        // the arc from -> to (both on the loop) that passes through `via`, or
        // (through = false) the one that does not
        auto arc = [&](int from, int to, int via, std::vector<int>& out, bool through = true) {
            const int i0 = index(from), i1 = index(to), iv = index(via);
            if (i0 == n || i1 == n || iv == n) return false;
            for (int dir : {1, -1}) {
                std::vector<int> path;
                bool passes = false;
                for (int i = i0;; i = (i + dir + n) % n) {
                    path.push_back(loop[size_t(i)]);
                    passes = passes || i == iv;
                    if (i == i1) break;
                }
                if (passes == through) {
                    out = path;
                    return true;
                }
            }
            return false;
        };
        std::vector<int> up, lo;
        if (!arc(eye.upper[u0], eye.upper[u1], eye.upper[(u0 + u1) / 2], up) ||
            !arc(eye.lower[l0], eye.lower[l1], eye.lower[(l0 + l1) / 2], lo))
            continue;
        // the arcs may share their ends (a canthus on the hole), nothing else
        std::vector<int> inner_u(up.begin() + 1, up.end() - 1), inner_l(lo.begin() + 1, lo.end() - 1);
        std::sort(inner_u.begin(), inner_u.end());
        std::sort(inner_l.begin(), inner_l.end());
        std::vector<int> common;
        std::set_intersection(inner_u.begin(), inner_u.end(), inner_l.begin(), inner_l.end(), std::back_inserter(common));
        if (!common.empty()) continue;
        // Where the hole ends in a column of several rays, its short side runs
        // between the margins' ends: its upper half joins the upper margin, its
        // lower half the lower one, so the lids close over it too.
        for (int end = 0; end < 2; ++end) {
            const int ue = end == 0 ? up.front() : up.back(), le = end == 0 ? lo.front() : lo.back();
            std::vector<int> side;
            if (ue == le || !arc(ue, le, eye.upper[(u0 + u1) / 2], side, false) || side.size() < 3) continue;
            const size_t inner = side.size() - 2, half = (inner + 1) / 2;
            std::vector<int> to_upper(side.begin() + 1, side.begin() + 1 + long(half));
            std::vector<int> to_lower(side.begin() + 1 + long(half), side.end() - 1);
            // along each margin from the side's middle to the margin's end
            if (end == 0) {
                std::reverse(to_upper.begin(), to_upper.end());
                up.insert(up.begin(), to_upper.begin(), to_upper.end());
                lo.insert(lo.begin(), to_lower.begin(), to_lower.end());
            } else {
                up.insert(up.end(), to_upper.begin(), to_upper.end());
                std::reverse(to_lower.begin(), to_lower.end());
                lo.insert(lo.end(), to_lower.begin(), to_lower.end());
            }
        }
        auto splice = [](const std::vector<int>& m, size_t first, size_t last, const std::vector<int>& mid) {
            std::vector<int> out(m.begin(), m.begin() + long(first));
            out.insert(out.end(), mid.begin(), mid.end());
            out.insert(out.end(), m.begin() + long(last) + 1, m.end());
            return out;
        };
        eye.upper = splice(eye.upper, u0, u1, up);
        eye.lower = splice(eye.lower, l0, l1, lo);
    }
}

// The inner corners of an opening's stair: where the hole's height changes by
// a row from one column to the next, a grid cell has three skin corners and
// one ray inside the opening, and its two kept neighbours make the border turn
// twice by 90 degrees there. The triangle of its three skin corners fills it,
// so the border crosses the cell along its diagonal (a turn of 45 degrees on
// a square cell) and the corner node between becomes interior. Only where both
// of that triangle's grid edges are already borders of kept cells: the result
// stays a manifold whose border is one loop per opening. Counter-clockwise in
// (u, v) like every cell's triangles.
template <class NodeAt>
void fill_opening_corners(const RangeImage& range, const FaceGrid& grid, const std::vector<GridOpening>& openings,
                          NodeAt&& N, std::vector<Eigen::Vector3i>& tris) {
    if (openings.empty()) return;
    const int J = grid.J(), R = range.rows;
    std::vector<uint8_t> inside(size_t(R) * range.cols, 0);  // rays of an opening
    for (const GridOpening& o : openings)
        for (size_t k = 0; k < o.upper.size(); ++k) {
            const int col = ((o.first_col + int(k)) % range.cols + range.cols) % range.cols;
            for (int r = 0; r < R; ++r)
                if (r > o.lower[k] && r < o.upper[k]) inside[size_t(r) * range.cols + col] = 1;
        }
    std::map<std::pair<int, int>, int> uses;
    for (const Eigen::Vector3i& t : tris)
        for (int k = 0; k < 3; ++k) ++uses[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    auto border = [&](int a, int b) {
        auto it = uses.find({std::min(a, b), std::max(a, b)});
        return it != uses.end() && it->second == 1;
    };
    std::vector<Eigen::Vector3i> added;
    for (int r = 0; r + 1 < R; ++r)
        for (int j = 0; j + 1 < J; ++j) {
            if (grid.has(r, j)) continue;
            // corners a (r, j), b (r, j + 1), c (r + 1, j + 1), d (r + 1, j)
            const int rr[4] = {r, r, r + 1, r + 1}, jj[4] = {j, j + 1, j + 1, j};
            int missing = -1, holes = 0;
            bool others = true;
            for (int q = 0; q < 4; ++q) {
                if (inside[size_t(rr[q]) * range.cols + grid.sel[size_t(jj[q])].first]) {
                    missing = q;
                    ++holes;
                } else if (N(rr[q], jj[q]) < 0 || !skin_ray(range, grid.left_out, rr[q], grid.sel[size_t(jj[q])].first)) {
                    others = false;
                }
            }
            if (holes != 1 || !others) continue;
            // the three skin corners after the missing one, counter-clockwise
            const int p = N(rr[(missing + 1) % 4], jj[(missing + 1) % 4]), q = N(rr[(missing + 2) % 4], jj[(missing + 2) % 4]),
                      s = N(rr[(missing + 3) % 4], jj[(missing + 3) % 4]);
            if (!border(p, q) || !border(q, s)) continue;
            added.push_back({p, q, s});
        }
    tris.insert(tris.end(), added.begin(), added.end());
}

}  // namespace

void validate_range_image(const RangeImage& range) {
    const std::string name = "RangeImage";
    if (range.rows < 2 || range.cols < 2)
        fail_input(name, "rows/cols", "needs at least 2 x 2 rays", dims(range.rows, range.cols));
    if (!(range.dy > 0) || !std::isfinite(range.dy)) fail_input(name, "dy", "must be > 0", std::to_string(range.dy));
    if (!(range.dtheta > 0) || !std::isfinite(range.dtheta))
        fail_input(name, "dtheta", "must be > 0", std::to_string(range.dtheta));
    const std::string want = dims(range.rows, range.cols);
    auto check = [&](const char* field, Eigen::Index r, Eigen::Index c, bool optional) {
        if (optional && r == 0 && c == 0) return;
        if (r != range.rows || c != range.cols)
            fail_input(name, field, "size must be rows x cols = " + want, dims(r, c));
    };
    check("skin_radius", range.skin_radius.rows(), range.skin_radius.cols(), false);
    check("bone_radius", range.bone_radius.rows(), range.bone_radius.cols(), true);
    check("bone_label", range.bone_label.rows(), range.bone_label.cols(), true);
    check("modulus_kpa", range.modulus_kpa.rows(), range.modulus_kpa.cols(), true);
    check("region", range.region.rows(), range.region.cols(), true);
    check("feature", range.feature.rows(), range.feature.cols(), true);
    if (!range.layers.empty() && range.layers.size() != size_t(range.rows) * range.cols)
        fail_input(name, "layers", "must hold rows * cols = " + std::to_string(range.rows * range.cols) + " rays",
                   std::to_string(range.layers.size()));
}

bool covers_full_circle(const RangeImage& range) {
    return std::abs(range.cols * range.dtheta - 2 * kPi) < 0.5 * range.dtheta;
}

SurfaceMesh regular_mesh(const RangeImage& range, const RegularMeshOptions& options) {
    validate_range_image(range);
    const FaceGrid grid = face_grid(range, options);
    const bool full = grid.full;
    const std::vector<std::pair<int, double>>& sel = grid.sel;
    const int J = grid.J(), R = range.rows;
    auto opening_col = [&](const GridOpening& o, size_t k) {
        return ((o.first_col + int(k)) % range.cols + range.cols) % range.cols;
    };
    auto valid = [&](int r, int j) { return skin_ray(range, grid.left_out, r, sel[size_t(j)].first); };
    auto C = [&](int r, int j) { return grid.has(r, j); };

    // Reference radius: median skin radius of the used rays.
    SurfaceMesh mesh;
    if (options.r_ref_mm > 0) {
        mesh.r_ref = options.r_ref_mm;
    } else {
        std::vector<double> radii;
        for (int r = 0; r < R; ++r)
            for (int j = 0; j < J; ++j)
                if (valid(r, j)) radii.push_back(range.skin_radius(r, sel[j].first));
        std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
        mesh.r_ref = radii[radii.size() / 2];
    }

    // Nodes: corners of kept cells.
    std::vector<int> node(size_t(R) * J, -1);
    auto N = [&](int r, int j) -> int& { return node[size_t(r) * J + j]; };
    int nv = 0;
    for (int r = 0; r + 1 < R; ++r)
        for (int j = 0; j + 1 < J; ++j)
            if (C(r, j))
                for (int dr = 0; dr < 2; ++dr)
                    for (int dj = 0; dj < 2; ++dj)
                        if (N(r + dr, j + dj) < 0) N(r + dr, j + dj) = nv++;
    mesh.V.resize(nv, 3);
    mesh.UV.resize(nv, 2);
    mesh.ray.resize(nv, 2);
    for (int r = 0; r < R; ++r)
        for (int j = 0; j < J; ++j) {
            const int i = N(r, j);
            if (i < 0) continue;
            const int col = sel[j].first;
            mesh.V.row(i) = range.point(r, col, range.skin_radius(r, col)).transpose();
            // Use the selected (possibly wrapped or seam-shifted) angle, not the column's raw angle.
            mesh.UV(i, 0) = mesh.r_ref * sel[j].second;
            mesh.UV(i, 1) = range.y0 + r * range.dy;
            mesh.ray(i, 0) = r;
            mesh.ray(i, 1) = col;
        }
    if (full)
        for (int r = 0; r < R; ++r)
            if (N(r, 0) >= 0 && N(r, J - 1) >= 0) mesh.seam.push_back({N(r, 0), N(r, J - 1)});

    // Openings: their border nodes, margin by margin from the first column to the last.
    for (const GridOpening& o : options.openings) {
        LidOpening lid;
        lid.name = o.name;
        for (size_t k = 0; k < o.upper.size(); ++k) {
            const int col = opening_col(o, k);
            int j = -1;
            for (int q = 0; q < J; ++q)
                if (sel[q].first == col) j = q;
            if (j < 0) continue;
            int lo = -1, hi = -1;
            for (int r = 0; r < R; ++r)
                if (r > o.lower[k] && r < o.upper[k]) {
                    if (lo < 0) lo = r;
                    hi = r;
                }
            if (lo < 0) {
                // No ray inside (the canthi): the margins meet at the nearest node.
                const int r = int(std::lround(0.5 * (o.upper[k] + o.lower[k])));
                if (r >= 0 && r < R && N(r, j) >= 0 && (k == 0 || k + 1 == o.upper.size())) {
                    lid.upper.push_back(N(r, j));
                    lid.lower.push_back(N(r, j));
                }
                continue;
            }
            if (hi + 1 < R && N(hi + 1, j) >= 0) lid.upper.push_back(N(hi + 1, j));
            if (lo - 1 >= 0 && N(lo - 1, j) >= 0) lid.lower.push_back(N(lo - 1, j));
        }
        if (lid.upper.size() >= 2 && lid.lower.size() >= 2) mesh.eyes.push_back(std::move(lid));
    }

    // Cuts: per selected column, the cut's row there; the doubled nodes.
    struct CutColumn { int cut = -1, row = -1; };
    std::vector<CutColumn> cut_at(static_cast<size_t>(J));
    std::vector<int> upper_copy(size_t(nv), -1);
    int copies = 0;
    std::vector<int> selected_of(size_t(range.cols), -1);
    for (int j = 0; j < J; ++j)
        if (!(full && j == J - 1)) selected_of[size_t(sel[j].first)] = j;
    for (size_t k = 0; k < options.cuts.size(); ++k) {
        const GridCut& g = options.cuts[k];
        const std::string field = "cuts[" + std::to_string(k) + "] (" + g.name + ")";
        if (g.rows.size() < 3) fail_input("regular mesh options", field, "needs at least 3 columns");
        SkinCut cut;
        cut.name = g.name;
        int prev_j = -1;
        for (size_t i = 0; i < g.rows.size(); ++i) {
            const int col = ((g.first_col + int(i)) % range.cols + range.cols) % range.cols;
            const int j = selected_of[size_t(col)], r = g.rows[i];
            if (j < 0 || (prev_j >= 0 && j != prev_j + 1))
                fail_input("regular mesh options", field, "column outside the angular range or not adjacent",
                           std::to_string(col));
            if (r < 0 || r >= R || N(r, j) < 0)
                fail_input("regular mesh options", field, "the cut leaves the mesh at column " + std::to_string(col),
                           "row " + std::to_string(r));
            if (i > 0 && std::abs(r - g.rows[i - 1]) > 1)
                fail_input("regular mesh options", field, "jumps more than one row at column " + std::to_string(col),
                           std::to_string(g.rows[i - 1]) + " -> " + std::to_string(r));
            if (cut_at[size_t(j)].cut >= 0)
                fail_input("regular mesh options", field, "crosses another cut at column " + std::to_string(col));
            cut_at[size_t(j)] = {int(k), r};
            const int on_cut = N(r, j);
            if (i == 0 || i + 1 == g.rows.size()) {
                cut.ends.push_back(on_cut);
            } else {
                upper_copy[size_t(on_cut)] = nv + copies++;
                cut.pairs.push_back({upper_copy[size_t(on_cut)], on_cut});
            }
            prev_j = j;
        }
        mesh.cuts.push_back(std::move(cut));
    }
    if (copies > 0) {
        mesh.V.conservativeResize(nv + copies, 3);
        mesh.UV.conservativeResize(nv + copies, 2);
        mesh.ray.conservativeResize(nv + copies, 2);
        for (int i = 0; i < nv; ++i)
            if (upper_copy[size_t(i)] >= 0) {
                mesh.V.row(upper_copy[size_t(i)]) = mesh.V.row(i);
                mesh.UV.row(upper_copy[size_t(i)]) = mesh.UV.row(i);
                mesh.ray.row(upper_copy[size_t(i)]) = mesh.ray.row(i);
            }
    }

    // Triangles, counter-clockwise in (u, v): u grows with j, v with r.
    std::vector<Eigen::Vector3i> tris;
    tris.reserve(size_t(grid.kept) * 2);
    auto upper = [&](int i) { return upper_copy[size_t(i)] >= 0 ? upper_copy[size_t(i)] : i; };
    auto emit = [&](int a, int b, int c, bool above) {
        if (above) tris.push_back({upper(a), upper(b), upper(c)});
        else tris.push_back({a, b, c});
    };
    for (int r = 0; r + 1 < R; ++r)
        for (int j = 0; j + 1 < J; ++j) {
            if (!C(r, j)) continue;
            const int a = N(r, j), b = N(r, j + 1), c = N(r + 1, j + 1), d = N(r + 1, j);
            const CutColumn& l = cut_at[size_t(j)];
            const CutColumn& rt = cut_at[size_t(j + 1)];
            if (l.cut >= 0 && l.cut == rt.cut) {
                // The cut runs through this cell column from row l.row to row rt.row.
                const int lo = std::min(l.row, rt.row);
                if (l.row == rt.row || r != lo) {
                    // Wholly above or below: along a level cut the cell on the cut row is above it.
                    const bool up = l.row == rt.row ? r >= lo : r > lo;
                    const double ac = (mesh.V.row(a) - mesh.V.row(c)).squaredNorm();
                    const double bd = (mesh.V.row(b) - mesh.V.row(d)).squaredNorm();
                    if (ac <= bd) { emit(a, b, c, up); emit(a, c, d, up); }
                    else { emit(a, b, d, up); emit(b, c, d, up); }
                } else if (rt.row == l.row + 1) {
                    // Diagonal (r, j) - (r + 1, j + 1): below it a, b, c; above it a, c, d.
                    emit(a, b, c, false);
                    emit(a, c, d, true);
                } else {
                    // Diagonal (r + 1, j) - (r, j + 1): below it a, b, d; above it b, c, d.
                    emit(a, b, d, false);
                    emit(b, c, d, true);
                }
                continue;
            }
            const double ac = (mesh.V.row(a) - mesh.V.row(c)).squaredNorm();
            const double bd = (mesh.V.row(b) - mesh.V.row(d)).squaredNorm();
            if (ac <= bd) {
                tris.push_back({a, b, c});
                tris.push_back({a, c, d});
            } else {
                tris.push_back({a, b, d});
                tris.push_back({b, c, d});
            }
        }
    fill_opening_corners(range, grid, options.openings, N, tris);
    mesh.F.resize(Eigen::Index(tris.size()), 3);
    for (size_t t = 0; t < tris.size(); ++t) mesh.F.row(Eigen::Index(t)) = tris[t].transpose();
    complete_margins(mesh);
    return mesh;
}

}  // namespace mimik
