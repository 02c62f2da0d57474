#include "acquire/scan/read_mesh_file.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <sys/stat.h>

namespace mimik {
namespace {

using Matrix4 = Eigen::Matrix4d;

// Resource limits on what a file may make the reader build: vertices summed
// over every instance of every mesh (a head scan has at most a few million),
// and the size of an external buffer or image file it names.
constexpr size_t kMaxVertices = size_t(1) << 26;
constexpr uint64_t kMaxExternalFileBytes = uint64_t(1) << 31;

// File access for tinygltf: regular files only (no devices, FIFOs or folders),
// at most kMaxExternalFileBytes, paths used as written (no shell expansion),
// and no writing.
bool gltf_file_exists(const std::string& p, void*) {
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
std::string gltf_expand_path(const std::string& p, void*) { return p; }
bool gltf_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& p, void*) {
    struct stat st;
    if (stat(p.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
        if (err) *err += "not a regular file: " + p;
        return false;
    }
    if (uint64_t(st.st_size) > kMaxExternalFileBytes) {
        if (err) *err += "file larger than 2 GiB: " + p;
        return false;
    }
    try {
        const std::vector<uint8_t> bytes = read_file(p);
        out->assign(bytes.begin(), bytes.end());
    } catch (const Error& e) {
        if (err) *err += e.what();
        return false;
    }
    return true;
}
bool gltf_write_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "the scan reader writes no files";
    return false;
}

// Images through core's decoder (size limits before decoding), 8 bits per channel.
bool gltf_load_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                     const unsigned char* bytes, int size, void* user) {
    try {
        const Image im = decode_image(bytes, size_t(std::max(size, 0)),
                                      0, *static_cast<const std::string*>(user) + ": images[" + std::to_string(index) + "]");
        image->width = im.width;
        image->height = im.height;
        image->component = im.channels;
        image->bits = 8;
        image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
        image->image.assign(im.pixels.begin(), im.pixels.end());
    } catch (const Error& e) {
        if (err) *err += e.what();
        return false;
    }
    return true;
}

Matrix4 node_matrix(const tinygltf::Node& node) {
    Matrix4 m = Matrix4::Identity();
    if (node.matrix.size() == 16) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[size_t(c * 4 + r)];
        return m;
    }
    Eigen::Affine3d a = Eigen::Affine3d::Identity();
    if (node.translation.size() == 3) a.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)
        a.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
    if (node.scale.size() == 3) a.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    return a.matrix();
}

// Reads accessor element i, component c, as double (normalised integers scaled).
// Every size is checked without overflow: the accessor's elements must lie
// inside its bufferView, and the bufferView inside its buffer.
class AccessorView {
public:
    AccessorView(const tinygltf::Model& model, int index, const std::string& path, const std::string& what)
        : path_(path), what_(what) {
        if (index < 0 || index >= int(model.accessors.size())) fail_input(path, what, "accessor index out of range", std::to_string(index));
        acc_ = &model.accessors[size_t(index)];
        if (acc_->bufferView < 0 || acc_->bufferView >= int(model.bufferViews.size()))
            fail_input(path, what, "accessor without a valid bufferView (sparse-only accessors are not supported)");
        const tinygltf::BufferView& view = model.bufferViews[size_t(acc_->bufferView)];
        if (view.buffer < 0 || view.buffer >= int(model.buffers.size())) fail_input(path, what, "bufferView with a bad buffer index");
        const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
        components_ = tinygltf::GetNumComponentsInType(uint32_t(acc_->type));
        component_size_ = tinygltf::GetComponentSizeInBytes(uint32_t(acc_->componentType));
        if (components_ <= 0 || component_size_ <= 0) fail_input(path, what, "unsupported accessor type");
        const size_t element = size_t(components_) * size_t(component_size_);
        const int stride = acc_->ByteStride(view);
        if (stride <= 0) fail_input(path, what, "invalid byteStride", std::to_string(view.byteStride));
        stride_ = size_t(stride);
        if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
            fail_input(path, what, "bufferView reaches past the end of its buffer (" + std::to_string(data.size()) + " bytes)",
                       std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength));
        if (acc_->byteOffset > view.byteLength)
            fail_input(path, what, "accessor byteOffset beyond its bufferView", std::to_string(acc_->byteOffset));
        const size_t room = view.byteLength - acc_->byteOffset;  // bytes from the first element to the view's end
        if (acc_->count > 0 && (room < element || (acc_->count - 1) > (room - element) / stride_))
            fail_input(path, what, "accessor count reaches past the end of its bufferView (" +
                                       std::to_string(view.byteLength) + " bytes)",
                       std::to_string(acc_->count));
        base_ = view.byteOffset + acc_->byteOffset;
        data_ = data.data();
    }
    size_t count() const { return acc_->count; }
    int components() const { return components_; }
    double get(size_t i, int c) const {
        const unsigned char* p = data_ + base_ + stride_ * i + size_t(c * component_size_);
        switch (acc_->componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return acc_->normalized ? v / 65535.0 : v; }
            case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return acc_->normalized ? std::max(v / 32767.0, -1.0) : v; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { return acc_->normalized ? *p / 255.0 : *p; }
            case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return acc_->normalized ? std::max(v / 127.0, -1.0) : v; }
            case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); return v; }
        }
        fail_input(path_, what_, "unsupported component type", std::to_string(acc_->componentType));
    }

private:
    const tinygltf::Accessor* acc_ = nullptr;
    const unsigned char* data_ = nullptr;
    size_t base_ = 0, stride_ = 0;
    int components_ = 0, component_size_ = 0;
    std::string path_, what_;
};

struct Collector {
    const tinygltf::Model& model;
    const std::string& path;
    std::vector<double> v, tc;
    std::vector<int> f;
    bool all_textured = true;
    int texture_image = -1;

    void add_primitive(const tinygltf::Primitive& prim, const Matrix4& m, const std::string& what) {
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1)
            return;  // points and lines carry no surface
        auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) fail_input(path, what, "primitive without POSITION");
        AccessorView pos(model, pos_it->second, path, what + ".attributes.POSITION");
        if (pos.components() != 3) fail_input(path, what + ".attributes.POSITION", "must be VEC3");
        if (pos.count() > kMaxVertices - v.size() / 3)
            fail_input(path, what + ".attributes.POSITION",
                       "the scene holds more than " + std::to_string(kMaxVertices) + " vertices (instanced meshes count once per node)",
                       std::to_string(v.size() / 3 + pos.count()));
        const int base = int(v.size() / 3);
        for (size_t i = 0; i < pos.count(); ++i) {
            const Eigen::Vector4d p = m * Eigen::Vector4d(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2), 1);
            if (!p.allFinite()) fail_input(path, what + ".attributes.POSITION", "non-finite position at element " + std::to_string(i));
            v.insert(v.end(), {p.x(), p.y(), p.z()});
        }
        auto tc_it = prim.attributes.find("TEXCOORD_0");
        if (tc_it != prim.attributes.end()) {
            AccessorView t(model, tc_it->second, path, what + ".attributes.TEXCOORD_0");
            if (t.count() != pos.count() || t.components() != 2) fail_input(path, what + ".attributes.TEXCOORD_0", "must be VEC2 with one entry per position");
            // glTF's v runs down the image; ScanMesh uses the OBJ convention (v up).
            for (size_t i = 0; i < t.count(); ++i) {
                const double s0 = t.get(i, 0), t0 = t.get(i, 1);
                if (!std::isfinite(s0) || !std::isfinite(t0))
                    fail_input(path, what + ".attributes.TEXCOORD_0", "non-finite texture coordinate at element " + std::to_string(i));
                tc.insert(tc.end(), {s0, 1.0 - t0});
            }
            if (texture_image < 0 && prim.material >= 0 && prim.material < int(model.materials.size())) {
                const int tex = model.materials[size_t(prim.material)].pbrMetallicRoughness.baseColorTexture.index;
                if (tex >= 0 && tex < int(model.textures.size())) texture_image = model.textures[size_t(tex)].source;
            }
        } else {
            all_textured = false;
            tc.resize(v.size() / 3 * 2, 0.0);
        }
        std::vector<int> idx;
        if (prim.indices >= 0) {
            AccessorView ind(model, prim.indices, path, what + ".indices");
            for (size_t i = 0; i < ind.count(); ++i) {
                const double k = ind.get(i, 0);
                if (!(k >= 0 && k < double(pos.count()))) fail_input(path, what + ".indices", "index out of range at element " + std::to_string(i), number_text(k));
                idx.push_back(int(k));
            }
        } else {
            for (size_t i = 0; i < pos.count(); ++i) idx.push_back(int(i));
        }
        const bool flip = m.topLeftCorner<3, 3>().determinant() < 0;
        auto tri = [&](int a, int b, int c) {
            if (flip) std::swap(b, c);
            f.insert(f.end(), {base + a, base + b, base + c});
        };
        if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 2; i < idx.size(); ++i)
                (i % 2) ? tri(idx[i - 1], idx[i - 2], idx[i]) : tri(idx[i - 2], idx[i - 1], idx[i]);
        } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
            for (size_t i = 2; i < idx.size(); ++i) tri(idx[0], idx[i - 1], idx[i]);
        } else {
            for (size_t i = 0; i + 2 < idx.size(); i += 3) tri(idx[i], idx[i + 1], idx[i + 2]);
        }
    }

    // Walks the scene graph depth first (children in order, as a recursive walk
    // would) with an explicit stack, visiting each node once: glTF nodes have at
    // most one parent and the graph has no cycles, so a node reached twice
    // (listed twice, two parents, a cycle) is an error, not an exponential walk.
    void add_scene(const std::vector<int>& roots) {
        std::vector<uint8_t> visited(model.nodes.size(), 0);
        std::vector<std::pair<int, Matrix4>> stack;
        for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.emplace_back(*r, Matrix4::Identity());
        while (!stack.empty()) {
            const int index = stack.back().first;
            const Matrix4 parent = stack.back().second;
            stack.pop_back();
            if (index < 0 || index >= int(model.nodes.size())) fail_input(path, "nodes", "node index out of range", std::to_string(index));
            if (visited[size_t(index)])
                fail_input(path, "nodes[" + std::to_string(index) + "]",
                           "node reached twice in the scene (a node has at most one parent, and no cycles)");
            visited[size_t(index)] = 1;
            const tinygltf::Node& node = model.nodes[size_t(index)];
            const Matrix4 m = parent * node_matrix(node);
            if (node.mesh >= 0) {
                if (node.mesh >= int(model.meshes.size())) fail_input(path, "nodes[" + std::to_string(index) + "].mesh", "mesh index out of range", std::to_string(node.mesh));
                const tinygltf::Mesh& mesh = model.meshes[size_t(node.mesh)];
                for (size_t p = 0; p < mesh.primitives.size(); ++p)
                    add_primitive(mesh.primitives[p], m, "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]");
            }
            for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, m);
        }
    }
};

}  // namespace

ScanMesh read_gltf(const std::string& path, std::string* format) {
    const std::vector<uint8_t> bytes = read_file(path);
    const size_t slash = path.find_last_of('/');
    return parse_gltf(bytes, path, slash == std::string::npos ? "." : path.substr(0, slash), format);
}

ScanMesh parse_gltf(const std::vector<uint8_t>& bytes, const std::string& path, const std::string& base_dir,
                    std::string* format) {
    if (bytes.size() > size_t(UINT32_MAX)) fail_input(path, "", "glTF file larger than 4 GiB", std::to_string(bytes.size()));
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    tinygltf::FsCallbacks fs = {gltf_file_exists, gltf_expand_path, gltf_read_file, gltf_write_file, nullptr};
    loader.SetFsCallbacks(fs);
    loader.SetImageLoader(gltf_load_image, const_cast<std::string*>(&path));
    std::string err, warn;
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir)
                        : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                     unsigned(bytes.size()), base_dir);
    if (!ok) fail_input(path, "", "cannot read glTF: " + (err.empty() ? warn : err));
    Collector c{model, path, {}, {}, {}, true, -1};
    std::vector<int> roots;
    if (model.defaultScene >= 0 && model.defaultScene < int(model.scenes.size())) roots = model.scenes[size_t(model.defaultScene)].nodes;
    else if (!model.scenes.empty()) roots = model.scenes[0].nodes;
    if (roots.empty()) {
        // No scene: every root node (one that is nobody's child).
        std::vector<bool> is_child(model.nodes.size(), false);
        for (const auto& n : model.nodes)
            for (int ch : n.children)
                if (ch >= 0 && ch < int(is_child.size())) is_child[size_t(ch)] = true;
        for (size_t i = 0; i < model.nodes.size(); ++i)
            if (!is_child[i]) roots.push_back(int(i));
    }
    c.add_scene(roots);
    if (c.f.empty()) fail_input(path, "meshes", "no triangles in the scene");
    ScanMesh mesh;
    mesh.V = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(c.v.data(), long(c.v.size() / 3), 3);
    mesh.F = Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(c.f.data(), long(c.f.size() / 3), 3);
    if (c.all_textured) {
        mesh.TC = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(c.tc.data(), long(c.tc.size() / 2), 2);
        mesh.FTC = mesh.F;
        if (c.texture_image >= 0 && c.texture_image < int(model.images.size())) {
            const tinygltf::Image& im = model.images[size_t(c.texture_image)];
            if (im.width > 0 && im.height > 0 && (im.component == 3 || im.component == 4) && im.bits == 8 &&
                im.image.size() == size_t(im.width) * size_t(im.height) * size_t(im.component)) {
                mesh.texture = Image(im.width, im.height, 3);
                for (size_t i = 0; i < size_t(im.width) * size_t(im.height); ++i)
                    for (int k = 0; k < 3; ++k) mesh.texture.pixels[i * 3 + size_t(k)] = im.image[i * size_t(im.component) + size_t(k)];
            }
        }
    }
    if (format) *format = glb ? "glb" : "gltf";
    return mesh;
}

}  // namespace mimik
