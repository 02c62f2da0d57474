#include "acquire/scan/clean_scan.hpp"

#include "acquire/common/surface_index.hpp"
#include "core/error.hpp"

#include <Eigen/Eigenvalues>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

namespace mimik {
namespace {

std::string percent(double part, double whole) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f%%", whole > 0 ? 100.0 * part / whole : 0.0);
    return buf;
}

int find_root(std::vector<int>& parent, int i) {
    while (parent[size_t(i)] != i) {
        parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
        i = parent[size_t(i)];
    }
    return i;
}

// Relative to the skin's bounding-box diagonal (unit-free): 1.5 % is 6 mm on a
// 400 mm head, 3x the spike tolerance of the range cleanup and above the 1-3 mm
// offsets of clothing helpers; a head is never flatter than 2 %.
constexpr double kLayerFraction = 0.015;
constexpr double kSlabFraction = 0.02;

template <typename Note>
void remove_helpers(const ScanMesh& mesh, std::vector<char>& keep, const std::vector<int>& component,
                    const std::map<int, double>& comp_area, const Note& note) {
    int skin = -1;
    double best = -1;
    int kept = 0;
    for (const auto& [root, area] : comp_area) {
        bool any = false;
        for (long f = 0; f < mesh.F.rows() && !any; ++f) any = keep[size_t(f)] && component[size_t(f)] == root;
        if (!any) continue;
        ++kept;
        if (area > best) { best = area; skin = root; }
    }
    if (kept < 2) return;
    std::vector<int> root_of(size_t(mesh.F.rows()), -1);
    std::vector<Eigen::Vector3i> skin_faces;
    for (long f = 0; f < mesh.F.rows(); ++f) {
        if (!keep[size_t(f)]) continue;
        root_of[size_t(f)] = component[size_t(f)];
        if (root_of[size_t(f)] == skin) skin_faces.push_back(mesh.F.row(f).transpose());
    }
    Eigen::MatrixXi SF(long(skin_faces.size()), 3);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (size_t k = 0; k < skin_faces.size(); ++k) {
        SF.row(long(k)) = skin_faces[k].transpose();
        for (int c = 0; c < 3; ++c) {
            lo = lo.cwiseMin(mesh.V.row(skin_faces[k][c]).transpose());
            hi = hi.cwiseMax(mesh.V.row(skin_faces[k][c]).transpose());
        }
    }
    const double size = (hi - lo).norm();
    if (!(size > 0)) return;
    const double sample = size * kLayerFraction / 4;  // samples 4 per layer tolerance
    const SurfaceIndex index(mesh.V, SF, sample * sample);
    int layers = 0, layer_faces = 0, slabs = 0, slab_faces = 0;
    for (const auto& [root, area] : comp_area) {
        if (root == skin) continue;
        std::vector<int> verts;
        int faces = 0;
        for (long f = 0; f < mesh.F.rows(); ++f)
            if (root_of[size_t(f)] == root) {
                ++faces;
                for (int c = 0; c < 3; ++c) verts.push_back(mesh.F(f, c));
            }
        if (!faces) continue;
        std::sort(verts.begin(), verts.end());
        verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
        // Flat: principal extents of the vertices.
        Eigen::MatrixXd P(long(verts.size()), 3);
        for (size_t k = 0; k < verts.size(); ++k) P.row(long(k)) = mesh.V.row(verts[k]);
        const Eigen::MatrixXd C = P.rowwise() - P.colwise().mean();
        const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C.transpose() * C / double(P.rows()))
                                       .eigenvalues()
                                       .cwiseMax(0.0)
                                       .cwiseSqrt();  // ascending
        const bool slab = ev[0] < kSlabFraction * ev[2];
        // Hugging the skin: nearest skin points, interior ones only, within the tolerance.
        int near = 0, tested = 0;
        const size_t step = std::max<size_t>(1, verts.size() / 2000);
        for (size_t k = 0; k < verts.size(); k += step) {
            const SurfaceIndex::Hit h = index.nearest(mesh.V.row(verts[k]).transpose());
            ++tested;
            if (!h.boundary && h.distance <= kLayerFraction * size) ++near;
        }
        const bool layer = !slab && near >= 0.8 * tested;
        if (!slab && !layer) continue;
        for (long f = 0; f < mesh.F.rows(); ++f)
            if (root_of[size_t(f)] == root) keep[size_t(f)] = 0;
        if (slab) { ++slabs; slab_faces += faces; }
        else { ++layers; layer_faces += faces; }
    }
    if (layers)
        note("layers over the skin (helper or duplicated surfaces within " + percent(kLayerFraction, 1.0) +
             " of its size): " + std::to_string(layers) + " with " + std::to_string(layer_faces) + " faces");
    if (slabs) note("flat slabs (helper planes): " + std::to_string(slabs) + " with " + std::to_string(slab_faces) + " faces");
}

}  // namespace

void keep_faces(ScanMesh& mesh, const std::vector<char>& keep) {
    const long nf = std::count(keep.begin(), keep.end(), 1);
    Eigen::MatrixXi F(nf, 3), FTC;
    const bool tc = mesh.FTC.rows() == mesh.F.rows() && mesh.TC.rows() > 0;
    if (tc) FTC.resize(nf, 3);
    long k = 0;
    for (long f = 0; f < mesh.F.rows(); ++f) {
        if (!keep[size_t(f)]) continue;
        F.row(k) = mesh.F.row(f);
        if (tc) FTC.row(k) = mesh.FTC.row(f);
        ++k;
    }
    std::vector<int> map(size_t(mesh.V.rows()), -1);
    int nv = 0;
    for (long f = 0; f < F.rows(); ++f)
        for (int c = 0; c < 3; ++c)
            if (map[size_t(F(f, c))] < 0) map[size_t(F(f, c))] = nv++;
    Eigen::MatrixXd V(nv, 3);
    for (long v = 0; v < mesh.V.rows(); ++v)
        if (map[size_t(v)] >= 0) V.row(map[size_t(v)]) = mesh.V.row(v);
    for (long f = 0; f < F.rows(); ++f)
        for (int c = 0; c < 3; ++c) F(f, c) = map[size_t(F(f, c))];
    mesh.V = V;
    mesh.F = F;
    if (tc) mesh.FTC = FTC;
}

void clean_scan(ScanMesh& mesh, double min_area_fraction, std::vector<std::string>* removed, const std::string& name) {
    auto note = [&](const std::string& s) { if (removed) removed->push_back(s); };
    const long nv = mesh.V.rows();
    if (nv == 0 || mesh.F.rows() == 0) fail_input(name, "faces", "the mesh is empty");
    const Eigen::Vector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
    const double diag = (hi - lo).norm();
    if (!(diag > 0)) fail_input(name, "vertices", "all vertices coincide");

    // 1. Merge vertices closer than 1e-7 of the diagonal (grid hashing, 27 neighbour cells).
    const double cell = 1e-7 * diag;
    std::unordered_map<long long, std::vector<int>> grid;
    auto key = [&](long long x, long long y, long long z) { return (x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL); };
    std::vector<int> rep(static_cast<size_t>(nv));
    int merged = 0;
    for (long v = 0; v < nv; ++v) {
        const Eigen::Vector3d p = mesh.V.row(v).transpose();
        const long long gx = (long long)std::floor((p.x() - lo.x()) / cell), gy = (long long)std::floor((p.y() - lo.y()) / cell),
                        gz = (long long)std::floor((p.z() - lo.z()) / cell);
        int found = -1;
        for (int dx = -1; dx <= 1 && found < 0; ++dx)
            for (int dy = -1; dy <= 1 && found < 0; ++dy)
                for (int dz = -1; dz <= 1 && found < 0; ++dz) {
                    auto it = grid.find(key(gx + dx, gy + dy, gz + dz));
                    if (it == grid.end()) continue;
                    for (int w : it->second)
                        if ((mesh.V.row(w).transpose() - p).norm() <= cell) { found = w; break; }
                }
        if (found >= 0) {
            rep[size_t(v)] = found;
            ++merged;
        } else {
            rep[size_t(v)] = int(v);
            grid[key(gx, gy, gz)].push_back(int(v));
        }
    }
    for (long f = 0; f < mesh.F.rows(); ++f)
        for (int c = 0; c < 3; ++c) mesh.F(f, c) = rep[size_t(mesh.F(f, c))];
    if (merged) note("merged duplicate vertices: " + std::to_string(merged));

    // 2. Degenerate faces: repeated corners or (near) zero area.
    std::vector<char> keep(size_t(mesh.F.rows()), 1);
    int degenerate = 0;
    const double min_area = 1e-12 * diag * diag;
    for (long f = 0; f < mesh.F.rows(); ++f) {
        const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
        const Eigen::Vector3d pa = mesh.V.row(a).transpose(), pb = mesh.V.row(b).transpose(), pc = mesh.V.row(c).transpose();
        if (a == b || b == c || a == c || 0.5 * (pb - pa).cross(pc - pa).norm() <= min_area) {
            keep[size_t(f)] = 0;
            ++degenerate;
        }
    }
    if (degenerate) note("degenerate faces: " + std::to_string(degenerate));

    // 3. Duplicate faces (same three vertices in any order).
    std::map<std::array<int, 3>, int> seen;
    int duplicates = 0;
    for (long f = 0; f < mesh.F.rows(); ++f) {
        if (!keep[size_t(f)]) continue;
        std::array<int, 3> k3 = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
        std::sort(k3.begin(), k3.end());
        if (!seen.emplace(k3, int(f)).second) {
            keep[size_t(f)] = 0;
            ++duplicates;
        }
    }
    if (duplicates) note("duplicate faces: " + std::to_string(duplicates));

    // 4. Non-manifold edges: an edge keeps its first two faces, larger ones first.
    //    The edge stays a seam between parts (step 5): a sheet welded onto the
    //    skin along a line (eyelashes, tear films and lid occlusion meshes of
    //    character-tool heads, sharing the lid margin's edges) is its own part.
    std::vector<double> area(size_t(mesh.F.rows()), 0);
    for (long f = 0; f < mesh.F.rows(); ++f) {
        const Eigen::Vector3d pa = mesh.V.row(mesh.F(f, 0)).transpose(), pb = mesh.V.row(mesh.F(f, 1)).transpose(),
                              pc = mesh.V.row(mesh.F(f, 2)).transpose();
        area[size_t(f)] = 0.5 * (pb - pa).cross(pc - pa).norm();
    }
    std::vector<int> by_area(size_t(mesh.F.rows()));
    std::iota(by_area.begin(), by_area.end(), 0);
    std::stable_sort(by_area.begin(), by_area.end(), [&](int x, int y) { return area[size_t(x)] > area[size_t(y)]; });
    auto edge = [&](long f, int c) {
        const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
        return std::make_pair(std::min(a, b), std::max(a, b));
    };
    std::map<std::pair<int, int>, std::vector<int>> edge_faces;  // kept faces in order, at most 2
    std::map<std::pair<int, int>, int> edge_uses;               // all faces that use the edge
    int non_manifold = 0;
    for (int f : by_area) {
        if (!keep[size_t(f)]) continue;
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
            const auto e = edge(f, c);
            ++edge_uses[e];
            auto it = edge_faces.find(e);
            if (it != edge_faces.end() && it->second.size() >= 2) ok = false;
        }
        if (!ok) {
            keep[size_t(f)] = 0;
            ++non_manifold;
            continue;
        }
        for (int c = 0; c < 3; ++c) edge_faces[edge(f, c)].push_back(f);
    }
    if (non_manifold) note("faces on non-manifold edges: " + std::to_string(non_manifold));

    // 5. Connected parts by area: faces joined across the edges two kept faces
    //    share; then, through shared corners, the pieces that have no face on a
    //    non-manifold seam (an edge a third face used). A sheet welded onto the
    //    skin along a seam stays a part of its own, a scan's fold touching it at
    //    a corner joins it.
    std::vector<int> parent(size_t(mesh.F.rows()));
    std::iota(parent.begin(), parent.end(), 0);
    auto join = [&](int a, int b) {
        const int r0 = find_root(parent, a), r1 = find_root(parent, b);
        if (r0 != r1) parent[size_t(r1)] = r0;
    };
    for (const auto& [e, faces] : edge_faces)
        if (faces.size() == 2 && edge_uses[e] == 2) join(faces[0], faces[1]);
    std::vector<char> seamed(size_t(mesh.F.rows()), 0);  // by piece root
    for (long f = 0; f < mesh.F.rows(); ++f)
        if (keep[size_t(f)])
            for (int c = 0; c < 3; ++c)
                if (edge_uses[edge(f, c)] > 2) seamed[size_t(find_root(parent, int(f)))] = 1;
    std::vector<int> piece(size_t(mesh.F.rows()));
    for (long f = 0; f < mesh.F.rows(); ++f) piece[size_t(f)] = find_root(parent, int(f));
    std::vector<int> first_face(size_t(nv), -1);
    for (long f = 0; f < mesh.F.rows(); ++f) {
        if (!keep[size_t(f)] || seamed[size_t(piece[size_t(f)])]) continue;
        for (int c = 0; c < 3; ++c) {
            const int v = mesh.F(f, c);
            if (first_face[size_t(v)] < 0) first_face[size_t(v)] = int(f);
            else join(first_face[size_t(v)], int(f));
        }
    }
    std::vector<int> component(size_t(mesh.F.rows()), -1);
    for (long f = 0; f < mesh.F.rows(); ++f)
        if (keep[size_t(f)]) component[size_t(f)] = find_root(parent, int(f));
    std::map<int, double> comp_area;
    std::map<int, int> comp_faces;
    double total = 0;
    for (long f = 0; f < mesh.F.rows(); ++f) {
        if (!keep[size_t(f)]) continue;
        const int r = component[size_t(f)];
        comp_area[r] += area[size_t(f)];
        comp_faces[r] += 1;
        total += area[size_t(f)];
    }
    double largest = 0;
    for (const auto& c : comp_area) largest = std::max(largest, c.second);
    int small = 0, small_faces = 0;
    double small_area = 0;
    for (long f = 0; f < mesh.F.rows(); ++f) {
        if (!keep[size_t(f)]) continue;
        if (comp_area[component[size_t(f)]] < min_area_fraction * largest) keep[size_t(f)] = 0;
    }
    for (const auto& c : comp_area)
        if (c.second < min_area_fraction * largest) {
            ++small;
            small_faces += comp_faces[c.first];
            small_area += c.second;
        }
    if (small)
        note("small components (eyes, teeth, hair bits, noise): " + std::to_string(small) + " with " +
             std::to_string(small_faces) + " faces, " + percent(small_area, total) + " of the area");

    // 6. Helper geometry of character-creation exports, among the components left
    //    other than the largest (the skin): a layer that hugs the skin (offset
    //    "tights" and hair helpers, duplicated layers: 80 % of its vertices within
    //    kLayerFraction of the skin's size from the skin's interior, not its open
    //    border, so a scan fragment beside the skin stays) and flat slabs (the
    //    thinnest principal extent under kSlabFraction of the widest). Neither is
    //    skin; left in, a layer outside the skin is what the rays see.
    remove_helpers(mesh, keep, component, comp_area, note);

    const long before = nv;
    keep_faces(mesh, keep);
    if (mesh.F.rows() == 0) fail_input(name, "faces", "no face is left after cleanup");
    const long unreferenced = before - mesh.V.rows() - merged;
    if (unreferenced > 0) note("unreferenced vertices: " + std::to_string(unreferenced));
}

}  // namespace mimik
