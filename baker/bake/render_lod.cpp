#include "bake/render_lod.hpp"

#include "core/error.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <array>
#include <vector>

namespace mimik {

namespace {

struct Traits : OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    typedef OpenMesh::Vec3d Normal;
    VertexAttributes(OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

// The largest normal change a collapse may cause (degrees): 60 keeps the
// silhouette and the lips' fold; OpenMesh's own default is 90.
constexpr double kMaxNormalDeviationDeg = 60.0;

}  // namespace

TriangleList decimate_for_rendering(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int target) {
    if (target < 1) fail_input("", "render_lod", "the triangle count must be >= 1", std::to_string(target));
    // Connected parts (the face, each eyeball, the inner mouth), by shared
    // nodes, numbered in the order of their first triangle. Each is decimated
    // alone to its share of the budget, so a small part is coarsened like the
    // rest instead of being collapsed away by one global order of quadric
    // errors (a 600-triangle eyeball cap vanished from a 5 000-triangle copy of
    // the demo head).
    std::vector<int> root(size_t(V.rows()));
    for (size_t i = 0; i < root.size(); ++i) root[i] = int(i);
    auto find = [&](int x) {
        while (root[size_t(x)] != x) x = root[size_t(x)] = root[size_t(root[size_t(x)])];
        return x;
    };
    for (Eigen::Index t = 0; t < F.rows(); ++t)
        for (int c = 1; c < 3; ++c) root[size_t(find(F(t, c)))] = find(F(t, 0));
    std::vector<int> part_of_root(size_t(V.rows()), -1);
    std::vector<std::vector<Eigen::Index>> part_triangles;
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
        int& p = part_of_root[size_t(find(F(t, 0)))];
        if (p < 0) {
            p = int(part_triangles.size());
            part_triangles.emplace_back();
        }
        part_triangles[size_t(p)].push_back(t);
    }
    struct Part {
        Mesh mesh;
        std::vector<uint32_t> node;  // the part's vertex handle -> node index
    };
    std::vector<Part> parts(part_triangles.size());
    // Triangles the halfedge structure cannot hold (non-manifold edges or
    // nodes, e.g. where the inner mouth meets the lips) are kept as they are,
    // their nodes locked so that no collapse removes them.
    std::vector<std::array<uint32_t, 3>> unheld;
    size_t manifold = 0;
    std::vector<int> local(size_t(V.rows()), -1);
    for (size_t p = 0; p < parts.size(); ++p) {
        Part& part = parts[p];
        std::vector<Mesh::VertexHandle> vh;
        for (const Eigen::Index t : part_triangles[p]) {
            Mesh::VertexHandle h[3];
            for (int c = 0; c < 3; ++c) {
                const int v = F(t, c);
                if (local[size_t(v)] < 0) {
                    local[size_t(v)] = int(vh.size());
                    vh.push_back(part.mesh.add_vertex(Mesh::Point(V(v, 0), V(v, 1), V(v, 2))));
                    part.node.push_back(uint32_t(v));
                }
                h[c] = vh[size_t(local[size_t(v)])];
            }
            if (part.mesh.add_face(h[0], h[1], h[2]).is_valid()) continue;
            unheld.push_back({uint32_t(F(t, 0)), uint32_t(F(t, 1)), uint32_t(F(t, 2))});
            for (const Mesh::VertexHandle x : h) part.mesh.status(x).set_locked(true);
        }
        manifold += part.mesh.n_faces();
    }
    const size_t budget = size_t(target) > unheld.size() ? size_t(target) - unheld.size() : 0;
    auto decimate = [](Mesh& mesh, size_t share) {
        if (share >= mesh.n_faces()) return mesh.n_faces();
        mesh.update_face_normals();
        OpenMesh::Decimater::DecimaterT<Mesh> decimater(mesh);
        OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
        OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle flipping;
        decimater.add(quadric);
        decimater.add(flipping);
        decimater.module(flipping).set_max_normal_deviation(kMaxNormalDeviationDeg);
        decimater.initialize();
        decimater.decimate_to_faces(0, share);
        size_t alive = 0;
        for (const Mesh::FaceHandle f : mesh.faces()) alive += !mesh.status(f).deleted();
        return alive;
    };
    // The smaller parts first, each to its share; the largest takes what is
    // left of the budget (a part whose locked nodes stop it above its share
    // is paid for by the largest).
    size_t largest = 0;
    for (size_t p = 1; p < parts.size(); ++p)
        if (parts[p].mesh.n_faces() > parts[largest].mesh.n_faces()) largest = p;
    size_t used = 0;
    for (size_t p = 0; p < parts.size(); ++p)
        if (p != largest)
            used += decimate(parts[p].mesh,
                             std::max<size_t>(1, budget * parts[p].mesh.n_faces() / std::max<size_t>(1, manifold)));
    if (!parts.empty()) decimate(parts[largest].mesh, std::max<size_t>(1, budget > used ? budget - used : 0));
    std::vector<std::array<uint32_t, 3>> kept;
    for (Part& part : parts) {
        // Without garbage collection, vertex handles stay the part's indices.
        const Mesh& mesh = part.mesh;
        for (const Mesh::FaceHandle f : mesh.faces()) {
            if (mesh.status(f).deleted()) continue;
            std::array<uint32_t, 3> t{};
            int k = 0;
            for (const Mesh::VertexHandle v : mesh.fv_range(f)) t[size_t(k++)] = part.node[size_t(v.idx())];
            kept.push_back(t);
        }
    }
    kept.insert(kept.end(), unheld.begin(), unheld.end());
    TriangleList out(Eigen::Index(kept.size()), 3);
    for (size_t t = 0; t < kept.size(); ++t)
        for (int c = 0; c < 3; ++c) out(Eigen::Index(t), c) = kept[t][size_t(c)];
    return out;
}

}  // namespace mimik
