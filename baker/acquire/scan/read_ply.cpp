#include "acquire/scan/read_mesh_file.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace mimik {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool scalar_from_name(const std::string& n, Scalar* s) {
    static const struct { const char* name; Scalar s; } kTypes[] = {
        {"char", Scalar::Int8},     {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},
        {"uint8", Scalar::UInt8},   {"short", Scalar::Int16},     {"int16", Scalar::Int16},
        {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},   {"int", Scalar::Int32},
        {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},     {"uint32", Scalar::UInt32},
        {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64},
        {"float64", Scalar::Float64}};
    for (const auto& t : kTypes)
        if (n == t.name) { *s = t.s; return true; }
    return false;
}

size_t scalar_size(Scalar s) {
    switch (s) {
        case Scalar::Int8: case Scalar::UInt8: return 1;
        case Scalar::Int16: case Scalar::UInt16: return 2;
        case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
        case Scalar::Float64: return 8;
    }
    return 1;
}

struct Property {
    std::string name;
    bool is_list = false;
    Scalar count_type = Scalar::UInt8;
    Scalar type = Scalar::Float32;
};

struct Element {
    std::string name;
    long count = 0;
    std::vector<Property> properties;
};

// Reads values from the body, ascii or binary, with bounds checks.
class Body {
public:
    Body(const std::string& path, const std::vector<uint8_t>& bytes, size_t start, int mode)
        : path_(path), bytes_(bytes), pos_(start), mode_(mode) {}

    double read(Scalar s, const std::string& what) {
        if (mode_ == 0) return read_ascii(what);
        const size_t n = scalar_size(s);
        if (pos_ + n > bytes_.size()) fail_input(path_, what, "file ends early (truncated binary PLY)");
        uint8_t b[8];
        std::memcpy(b, &bytes_[pos_], n);
        pos_ += n;
        if (mode_ == 2) for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
        switch (s) {
            case Scalar::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
            case Scalar::UInt8: return b[0];
            case Scalar::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
            case Scalar::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
            case Scalar::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
            case Scalar::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
            case Scalar::Float32: { float v; std::memcpy(&v, b, 4); return v; }
            case Scalar::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0;
    }

    // Bytes of the body not read yet.
    size_t remaining() const { return pos_ < bytes_.size() ? bytes_.size() - pos_ : 0; }

private:
    double read_ascii(const std::string& what) {
        while (pos_ < bytes_.size() && std::isspace(bytes_[pos_])) ++pos_;
        if (pos_ >= bytes_.size()) fail_input(path_, what, "file ends early (truncated ASCII PLY)");
        char buf[64];
        size_t n = 0;
        while (pos_ < bytes_.size() && !std::isspace(bytes_[pos_]) && n < sizeof(buf) - 1) buf[n++] = char(bytes_[pos_++]);
        buf[n] = '\0';
        char* end = nullptr;
        const double v = std::strtod(buf, &end);
        if (end != buf + n) fail_input(path_, what, "not a number", buf);
        return v;
    }

    const std::string& path_;
    const std::vector<uint8_t>& bytes_;
    size_t pos_;
    int mode_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

bool host_is_little_endian() {
    const uint16_t one = 1;
    uint8_t b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}

}  // namespace

ScanMesh read_ply(const std::string& path, std::string* format) { return parse_ply(read_file(path), path, format); }

ScanMesh parse_ply(const std::vector<uint8_t>& bytes, const std::string& path, std::string* format) {
    const std::string kEnd = "end_header";
    if (bytes.size() < 4 || std::memcmp(bytes.data(), "ply", 3) != 0 || (bytes[3] != '\n' && bytes[3] != '\r'))
        fail_input(path, "header", "not a PLY file (no 'ply' magic line)");
    // The header is text up to and including the "end_header" line.
    size_t header_end = std::string::npos;
    for (size_t i = 0; i + kEnd.size() <= bytes.size() && i < (1u << 20); ++i) {
        if (std::memcmp(&bytes[i], kEnd.data(), kEnd.size()) == 0 && (i == 0 || bytes[i - 1] == '\n')) {
            size_t j = i + kEnd.size();
            while (j < bytes.size() && bytes[j] != '\n') ++j;
            header_end = j + 1;
            break;
        }
    }
    if (header_end == std::string::npos) fail_input(path, "header", "no end_header line");
    std::istringstream header(std::string(bytes.begin(), bytes.begin() + long(std::min(header_end, bytes.size()))));
    std::string line;
    int mode = -1;
    std::vector<Element> elements;
    int line_no = 0;
    while (std::getline(header, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream ls(line);
        std::string word;
        ls >> word;
        const std::string where = "header line " + std::to_string(line_no);
        if (word == "format") {
            std::string f, version;
            ls >> f >> version;
            if (f == "ascii") mode = 0;
            else if (f == "binary_little_endian") mode = 1;
            else if (f == "binary_big_endian") mode = 2;
            else fail_input(path, where, "unknown PLY format", f);
        } else if (word == "element") {
            Element e;
            if (!(ls >> e.name >> e.count) || e.count < 0) fail_input(path, where, "bad element line", line);
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) fail_input(path, where, "property before any element", line);
            Property p;
            std::string t;
            ls >> t;
            if (t == "list") {
                std::string ct, vt;
                ls >> ct >> vt >> p.name;
                p.is_list = true;
                if (!scalar_from_name(ct, &p.count_type) || !scalar_from_name(vt, &p.type))
                    fail_input(path, where, "unknown list property type", line);
            } else {
                ls >> p.name;
                if (!scalar_from_name(t, &p.type)) fail_input(path, where, "unknown property type", t);
            }
            elements.back().properties.push_back(p);
        }
    }
    if (mode < 0) fail_input(path, "header", "missing format line");
    // Binary data in the host's byte order needs no swap.
    int body_mode = mode;
    if (mode == 1 && !host_is_little_endian()) body_mode = 2;
    else if (mode == 2 && !host_is_little_endian()) body_mode = 1;
    Body body(path, bytes, header_end, body_mode);

    std::vector<double> v, tc_vertex;
    std::vector<int> f, ftc;
    std::vector<double> tc_face;
    bool vertex_uv = false, face_uv = false;
    long n_vertices = -1;
    int vertex_elements = 0, face_elements = 0;
    for (const Element& e : elements) {
        const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
        // One of each: a second would index the first's vertices and could
        // differ in its texture coordinates (some faces with, some without).
        if ((is_vertex && ++vertex_elements > 1) || (is_face && ++face_elements > 1))
            fail_input(path, "element " + e.name, "declared twice in the header");
        int ix = -1, iy = -1, iz = -1, iu = -1, iv = -1, iface = -1, iftc = -1;
        for (size_t k = 0; k < e.properties.size(); ++k) {
            const std::string& n = e.properties[k].name;
            const int kk = int(k);
            if (n == "x") ix = kk; else if (n == "y") iy = kk; else if (n == "z") iz = kk;
            else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = kk;
            else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = kk;
            else if (n == "vertex_indices" || n == "vertex_index") iface = kk;
            else if (n == "texcoord") iftc = kk;
        }
        if (is_vertex) {
            if (ix < 0 || iy < 0 || iz < 0) fail_input(path, "element vertex", "needs properties x, y and z");
            vertex_uv = iu >= 0 && iv >= 0;
            n_vertices = e.count;
            v.reserve(std::min(size_t(e.count), bytes.size()) * 3);  // a hostile count must not allocate
        }
        if (is_face && iface < 0) fail_input(path, "element face", "needs a vertex_indices list");
        if (is_face && n_vertices < 0) fail_input(path, "element face", "comes before element vertex");
        if (is_face) face_uv = iftc >= 0;
        // An element without properties holds no bytes: nothing to read, however
        // many items it declares. Otherwise every item takes at least one byte per
        // property (binary: the scalar or list-count size; ASCII: a digit and a
        // separator), so a count the rest of the file cannot hold is an error,
        // reported before anything is read or allocated.
        if (e.properties.empty()) continue;
        {
            size_t min_item = 0;
            for (const Property& p : e.properties) min_item += mode == 0 ? 2 : scalar_size(p.is_list ? p.count_type : p.type);
            const size_t left = body.remaining() + (mode == 0 ? 1 : 0);  // ASCII: the last value needs no separator
            if (uint64_t(e.count) > left / min_item)
                fail_input(path, "element " + e.name,
                           "declares " + std::to_string(e.count) + " items but the file has only " +
                               std::to_string(body.remaining()) + " bytes left (truncated or corrupt header)",
                           std::to_string(e.count));
        }
        if (is_vertex && e.count > INT32_MAX) fail_input(path, "element vertex", "more than 2^31 vertices", std::to_string(e.count));
        std::vector<double> row(e.properties.size());
        std::vector<long> poly;
        std::vector<double> poly_tc;
        for (long i = 0; i < e.count; ++i) {
            const std::string what = "element " + e.name + "[" + std::to_string(i) + "]";
            for (size_t k = 0; k < e.properties.size(); ++k) {
                const Property& p = e.properties[k];
                if (!p.is_list) {
                    row[k] = body.read(p.type, what);
                    continue;
                }
                const double count = body.read(p.count_type, what);
                if (!(count >= 0 && count <= 1e6)) fail_input(path, what + "." + p.name, "bad list length", std::to_string(count));
                if (size_t(count) > body.remaining() / (mode == 0 ? 1 : scalar_size(p.type)) + 1)
                    fail_input(path, what + "." + p.name, "list longer than the rest of the file (truncated?)", std::to_string(long(count)));
                const long n = long(count);
                if (is_face && int(k) == iface) {
                    poly.resize(size_t(n));
                    for (long j = 0; j < n; ++j) {
                        const double idx = body.read(p.type, what);
                        if (!(idx >= 0 && idx < double(n_vertices)))
                            fail_input(path, what + "." + p.name, "vertex index out of range (" + std::to_string(n_vertices) + " vertices)", number_text(idx));
                        poly[size_t(j)] = long(idx);
                    }
                } else if (is_face && int(k) == iftc) {
                    poly_tc.resize(size_t(n));
                    for (long j = 0; j < n; ++j) {
                        poly_tc[size_t(j)] = body.read(p.type, what);
                        if (!std::isfinite(poly_tc[size_t(j)]))
                            fail_input(path, what + "." + p.name, "non-finite texture coordinate");
                    }
                } else {
                    for (long j = 0; j < n; ++j) body.read(p.type, what);
                }
            }
            if (is_vertex) {
                v.insert(v.end(), {row[size_t(ix)], row[size_t(iy)], row[size_t(iz)]});
                if (!std::isfinite(v[v.size() - 1]) || !std::isfinite(v[v.size() - 2]) || !std::isfinite(v[v.size() - 3]))
                    fail_input(path, what, "non-finite vertex coordinate");
                if (vertex_uv) {
                    if (!std::isfinite(row[size_t(iu)]) || !std::isfinite(row[size_t(iv)]))
                        fail_input(path, what, "non-finite texture coordinate");
                    tc_vertex.insert(tc_vertex.end(), {row[size_t(iu)], row[size_t(iv)]});
                }
            } else if (is_face) {
                const bool has_tc = face_uv && poly_tc.size() == 2 * poly.size();
                for (size_t k = 1; k + 1 < poly.size(); ++k) {
                    f.insert(f.end(), {int(poly[0]), int(poly[k]), int(poly[k + 1])});
                    if (face_uv) {
                        const size_t c[3] = {0, k, k + 1};
                        for (size_t j : c) {
                            ftc.push_back(int(tc_face.size() / 2));
                            tc_face.push_back(has_tc ? poly_tc[2 * j] : 0);
                            tc_face.push_back(has_tc ? poly_tc[2 * j + 1] : 0);
                        }
                    }
                }
            }
        }
    }
    if (v.empty()) fail_input(path, "element vertex", "no vertices");
    if (f.empty()) fail_input(path, "element face", "no faces (a point cloud is not a surface)");
    ScanMesh mesh;
    mesh.V = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(v.data(), long(v.size() / 3), 3);
    mesh.F = Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(f.data(), long(f.size() / 3), 3);
    if (face_uv) {
        mesh.TC = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(tc_face.data(), long(tc_face.size() / 2), 2);
        mesh.FTC = Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(ftc.data(), long(ftc.size() / 3), 3);
    } else if (vertex_uv) {
        mesh.TC = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(tc_vertex.data(), long(tc_vertex.size() / 2), 2);
        mesh.FTC = mesh.F;
    }
    if (format) *format = mode == 0 ? "ply-ascii" : mode == 1 ? "ply-binary-le" : "ply-binary-be";
    return mesh;
}

}  // namespace mimik
