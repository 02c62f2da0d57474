#include "cli/render_mix.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace mimik {

MixRenderer::MixRenderer(const mimik_avatar* avatar, const RenderView& view)
    : avatar_(avatar), view_(view) {
    mimik_renderer_desc desc{};
    desc.width = uint32_t(view.width);
    desc.height = uint32_t(view.height);
    const mimik_result r = mimik_renderer_create(&desc, &renderer_);
    if (r != MIMIK_SUCCESS)
        throw Error(ErrorKind::Internal,
                    std::string("cannot create the OSMesa renderer: ") + mimik_result_string(r));
    const size_t n = size_t(mimik_node_count(avatar)) * 3;
    positions_.resize(n);
    normals_.resize(n);
    rgba_.resize(size_t(view.width) * view.height * 4);
}

MixRenderer::~MixRenderer() { mimik_renderer_destroy(renderer_); }

Image MixRenderer::render(const std::vector<float>& weights, float yaw_degrees) {
    // The emotions in file order: mimik_blend_terms gives mimik_blend's bits.
    std::vector<mimik_term> terms;
    for (size_t i = 0; i < weights.size(); ++i) terms.push_back({MIMIK_FIELD_EMOTION, uint32_t(i), weights[i]});
    return render(terms, yaw_degrees);
}

Image MixRenderer::render(const std::vector<mimik_term>& terms, float yaw_degrees) {
    mimik_blend_terms_desc blend{};
    blend.terms = terms.data();
    blend.term_count = uint32_t(terms.size());
    blend.positions = positions_.data();
    blend.positions_count = positions_.size();
    blend.normals = normals_.data();
    blend.normals_count = normals_.size();
    blend.normal_mode = view_.normals;
    blend.simd = MIMIK_SIMD_AUTO;
    const mimik_result r = mimik_blend_terms(avatar_, &blend);
    if (r != MIMIK_SUCCESS)
        throw Error(ErrorKind::Internal, std::string("mimik_blend_terms failed: ") + mimik_result_string(r));
    return draw(yaw_degrees);
}

Image MixRenderer::draw(float yaw_degrees) {
    mimik_mesh_view mesh{};
    mesh.positions = positions_.data();
    mesh.normals = normals_.data();
    mesh.triangles = mimik_triangles(avatar_);
    mesh.node_count = mimik_node_count(avatar_);
    mesh.triangle_count = mimik_triangle_count(avatar_);
    mesh.texcoords = mimik_texcoords(avatar_);
    if (mesh.texcoords) {
        uint32_t w = 0, h = 0;
        mesh.texture_rgb8 = mimik_texture_rgb8(avatar_, &w, &h);
        mesh.texture_width = w;
        mesh.texture_height = h;
    }
    mimik_draw_desc draw{};
    float lo[3], hi[3];
    mimik_bounds(avatar_, lo, hi);
    draw.camera = mimik_camera_frame(lo, hi, yaw_degrees);
    for (int i = 0; i < 3; ++i) draw.background[i] = view_.background[i];
    draw.background[3] = 1;
    draw.wireframe = view_.wireframe ? 1 : 0;
    const mimik_result r = mimik_render(renderer_, &mesh, &draw, rgba_.data(), rgba_.size());
    if (r != MIMIK_SUCCESS)
        throw Error(ErrorKind::Internal, std::string("mimik_render failed: ") + mimik_result_string(r));
    Image out(view_.width, view_.height, 3);
    for (size_t i = 0, n = size_t(view_.width) * view_.height; i < n; ++i)
        for (int c = 0; c < 3; ++c) out.pixels[i * 3 + c] = rgba_[i * 4 + c];
    return out;
}

std::vector<mimik_term> parse_weights(const mimik_avatar* avatar, const std::string& spec) {
    // Where a name is looked for, in this order (muscle forces are not shapes).
    const std::pair<mimik_field_kind, const char*> kinds[] = {{MIMIK_FIELD_EMOTION, "emotions"},
                                                              {MIMIK_FIELD_ACTION_UNIT, "action units"},
                                                              {MIMIK_FIELD_BLENDSHAPE, "blendshapes"},
                                                              {MIMIK_FIELD_MUSCLE, "muscles"}};
    auto available = [&] {
        std::string s;
        const uint32_t emotions = mimik_field_count(avatar, MIMIK_FIELD_EMOTION);
        for (uint32_t i = 0; i < emotions; ++i)
            s += (i ? ", " : "") + std::string(mimik_field_name(avatar, MIMIK_FIELD_EMOTION, i));
        for (const auto& [kind, what] : kinds)
            if (kind != MIMIK_FIELD_EMOTION && mimik_field_count(avatar, kind) > 0)
                s += "; " + std::to_string(mimik_field_count(avatar, kind)) + " " + what;
        return s + ": mimik-bake inspect lists them";
    };
    std::stringstream ss(spec);
    std::string item;
    std::vector<mimik_term> terms;
    while (std::getline(ss, item, ',')) {
        if (item.empty()) continue;
        const size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            throw Error(ErrorKind::Usage, describe("", "--weights", "expected NAME=WEIGHT", item));
        const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
        char* end = nullptr;
        const double x = std::strtod(value.c_str(), &end);
        if (value.empty() || *end || !std::isfinite(x))
            throw Error(ErrorKind::Usage,
                        describe("", "--weights", "weight of " + name + " is not a number", value));
        mimik_term term{};
        bool found = false;
        for (const auto& [kind, what] : kinds) {
            if (mimik_find_field(avatar, kind, name.c_str(), &term.index) == MIMIK_SUCCESS) {
                term.kind = kind;
                found = true;
                break;
            }
        }
        if (!found)
            throw Error(ErrorKind::Usage,
                        describe("", "--weights", "no such field in the file (it has: " + available() + ")", name));
        for (const mimik_term& t : terms)
            if (t.kind == term.kind && t.index == term.index)
                throw Error(ErrorKind::Usage, describe("", "--weights", "field named twice", name));
        term.weight = float(x);
        terms.push_back(term);
    }
    return terms;
}

void parse_size(const std::string& spec, const std::string& flag, int& width, int& height) {
    const size_t x = spec.find_first_of("xX");
    // The two halves outlive strtol's end pointers (they point into them).
    const std::string ws = x == std::string::npos ? std::string() : spec.substr(0, x);
    const std::string hs = x == std::string::npos ? std::string() : spec.substr(x + 1);
    char* e1 = nullptr;
    char* e2 = nullptr;
    const long w = x == std::string::npos ? 0 : std::strtol(ws.c_str(), &e1, 10);
    const long h = x == std::string::npos ? 0 : std::strtol(hs.c_str(), &e2, 10);
    if (x == std::string::npos || ws.empty() || hs.empty() || *e1 || *e2 || w < 16 || h < 16 || w > 8192 ||
        h > 8192)
        throw Error(ErrorKind::Usage,
                    describe("", flag, "expected WIDTHxHEIGHT, each 16..8192 pixels", spec));
    width = int(w);
    height = int(h);
}

}  // namespace mimik
