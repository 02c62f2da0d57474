#include "cli/inspect_mimik.hpp"

#include "bake/motion_report.hpp"
#include "cli/run_summary.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <mimik.h>

#include <cstdio>
#include <memory>

namespace mimik {
namespace {

const char* kind_name(mimik_field_kind k) {
    switch (k) {
        case MIMIK_FIELD_EMOTION: return "emotion";
        case MIMIK_FIELD_MUSCLE: return "muscle";
        case MIMIK_FIELD_ACTION_UNIT: return "action_unit";
        case MIMIK_FIELD_MUSCLE_FORCE: return "muscle_force";
        case MIMIK_FIELD_BLENDSHAPE: return "blendshape";
        default: return "unknown";
    }
}

const char* encoding_name(mimik_encoding e) {
    switch (e) {
        case MIMIK_ENCODING_FLOAT32: return "float32";
        case MIMIK_ENCODING_FLOAT16: return "float16";
        case MIMIK_ENCODING_INT16: return "int16";
        default: return "unknown";
    }
}

size_t bytes_per_value(mimik_encoding e) { return e == MIMIK_ENCODING_FLOAT32 ? 4 : 2; }

std::string fmt(const char* f, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}

}  // namespace

InspectResult inspect_mimik(const std::string& path) {
    const std::vector<uint8_t> bytes = read_file(path);
    InspectResult result;
    mimik_avatar* raw = nullptr;
    mimik_load_desc desc{};
    desc.flags = MIMIK_LOAD_COPY;
    mimik_result r = mimik_load_memory(bytes.data(), bytes.size(), &desc, &raw);
    if (r == MIMIK_ERROR_CHECKSUM_MISMATCH) {
        result.checksum_ok = false;
        desc.flags |= MIMIK_LOAD_SKIP_CHECKSUM;
        r = mimik_load_memory(bytes.data(), bytes.size(), &desc, &raw);
    }
    if (r != MIMIK_SUCCESS)
        fail_input(path, "", std::string("not a valid .mimik file: ") + mimik_result_string(r));
    std::unique_ptr<mimik_avatar, void (*)(mimik_avatar*)> avatar(raw, mimik_free);

    nlohmann::json& j = result.report;
    const uint32_t nodes = mimik_node_count(raw), triangles = mimik_triangle_count(raw);
    float lo[3], hi[3];
    mimik_bounds(raw, lo, hi);
    uint32_t tw = 0, th = 0;
    const bool texture = mimik_texture_rgb8(raw, &tw, &th) != nullptr;
    size_t metadata = 0;
    mimik_metadata(raw, &metadata);
    j["file"] = path;
    j["bytes"] = bytes.size();
    j["checksum"] = result.checksum_ok ? "ok" : "mismatch";
    j["nodes"] = nodes;
    j["triangles"] = triangles;
    j["bounds_mm"] = {{"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}};
    j["texcoords"] = mimik_texcoords(raw) != nullptr;
    j["rest_normals"] = mimik_rest_normals(raw) != nullptr;
    j["texture"] = texture ? nlohmann::json{{"width", tw}, {"height", th}} : nlohmann::json(nullptr);
    j["metadata_bytes"] = metadata;
    j["fields"] = nlohmann::json::array();

    std::string& t = result.text;
    j["format_version"] = mimik_format_version(raw);
    t += path + ": " + format_bytes(bytes.size()) + ", format v" + std::to_string(mimik_format_version(raw)) +
         ", checksum " + (result.checksum_ok ? "verified" : "MISMATCH (the file is corrupted)") + "\n";
    t += "  nodes          " + format_count(nodes) + "\n";
    t += "  triangles      " + format_count(triangles) + "\n";
    j["render_lods"] = nlohmann::json::array();
    for (uint32_t l = 0; l < mimik_lod_count(raw); ++l) {
        uint32_t count = 0;
        mimik_lod_triangles(raw, l, &count);
        j["render_lods"].push_back(count);
        t += "  render copy    " + format_count(count) + " triangles (decimated, for rendering)\n";
    }
    t += "  bounds (mm)    x " + fmt("%.1f", lo[0]) + " .. " + fmt("%.1f", hi[0]) + ", y " +
         fmt("%.1f", lo[1]) + " .. " + fmt("%.1f", hi[1]) + ", z " + fmt("%.1f", lo[2]) + " .. " +
         fmt("%.1f", hi[2]) + "\n";
    t += std::string("  texcoords      ") + (mimik_texcoords(raw) ? "yes" : "no") + "\n";
    t += std::string("  rest normals   ") + (mimik_rest_normals(raw) ? "yes" : "no") + "\n";
    t += "  texture        " +
         (texture ? std::to_string(tw) + " x " + std::to_string(th) + " RGB (" +
                        format_bytes(size_t(tw) * th * 3) + ")"
                  : std::string("none")) +
         "\n";
    t += "  metadata       " + (metadata ? format_bytes(metadata) + " JSON" : std::string("none")) + "\n";

    char line[256];
    std::snprintf(line, sizeof line, "  %-12s %-28s %-8s %10s %11s %10s %15s %7s %11s\n", "kind", "field",
                  "encoding", "scale", "max error", "max |u|", "blocks stored", "normals", "~payload");
    bool any = false;
    for (int k = 0; k < MIMIK_FIELD_KIND_COUNT; ++k) {
        const auto kind = mimik_field_kind(k);
        const uint32_t count = mimik_field_count(raw, kind);
        j["field_counts"][kind_name(kind)] = count;
        for (uint32_t i = 0; i < count; ++i) {
            mimik_field_info info{};
            if (mimik_field_info_get(raw, kind, i, &info) != MIMIK_SUCCESS) continue;
            if (!any) t += "  fields\n" + std::string(line);
            any = true;
            const size_t payload = size_t(std::min<uint64_t>(uint64_t(info.stored_blocks) * info.block_size, nodes)) *
                                   3 * bytes_per_value(info.encoding) * (info.has_normal_deltas ? 2 : 1);
            const char* unit = kind == MIMIK_FIELD_MUSCLE_FORCE ? "N" : "mm";
            j["fields"].push_back({{"kind", kind_name(kind)},
                                   {"name", info.name},
                                   {"encoding", encoding_name(info.encoding)},
                                   {"scale", info.scale},
                                   {"max_error", info.max_error},
                                   {"max_abs", info.max_abs},
                                   {"unit", unit},
                                   {"block_size", info.block_size},
                                   {"block_count", info.block_count},
                                   {"stored_blocks", info.stored_blocks},
                                   {"normal_deltas", info.has_normal_deltas != 0},
                                   {"approx_payload_bytes", payload}});
            std::snprintf(line, sizeof line, "  %-12s %-28s %-8s %10.3g %8.4f %-2s %7.3f %-2s %6u / %-6u %7s %11s\n",
                          kind_name(kind), info.name, encoding_name(info.encoding), double(info.scale),
                          double(info.max_error), unit, double(info.max_abs), unit, info.stored_blocks,
                          info.block_count, info.has_normal_deltas ? "yes" : "no",
                          format_bytes(payload).c_str());
            t += line;
        }
    }
    if (!any) t += "  fields         none\n";
    // The bake's facial motion beside published measurements (metadata "motion").
    if (metadata) {
        size_t n = 0;
        const char* text = mimik_metadata(raw, &n);
        const nlohmann::json meta = nlohmann::json::parse(text, text + n, nullptr, false);
        if (meta.is_object() && meta.contains("motion")) {
            j["motion"] = meta["motion"];
            const std::vector<std::string> lines = measured_lines(meta["motion"]);
            if (!lines.empty()) t += "  facial motion (this head beside published measurements)\n";
            for (const std::string& l : lines) t += "    " + l + "\n";
        }
    }
    return result;
}

}  // namespace mimik
