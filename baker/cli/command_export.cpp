#include "cli/cli_context.hpp"
#include "cli/export_mimik_file.hpp"
#include "cli/loaded_avatar.hpp"
#include "cli/output_paths.hpp"
#include "cli/run_summary.hpp"
#include "core/error.hpp"

#include <cstdio>
#include <memory>
#include <utility>

namespace mimik {

void register_export_command(CLI::App& app, CliContext& context) {
    struct Options {
        std::string file;
        std::string out;
        bool animate = false;
        double seconds = 1.0;
        bool quantize = false;
        bool no_normals = false;
        std::string fields = "emotion";
    };
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "export", "Export a .mimik file as glTF 2.0 (.glb or .gltf): the neutral mesh with its texture "
                  "and one morph target per emotion, names in mesh.extras.targetNames");
    cmd->add_option("file", o->file, "the .mimik file")->required();
    cmd->add_option("-o,--out", o->out, "output .glb or .gltf [default: the input with .glb]");
    cmd->add_flag("--animate", o->animate,
                  "add an animation that cycles neutral -> each emotion -> neutral [default: false]");
    cmd->add_option("--seconds", o->seconds, "duration of one ramp of the animation (s) [default: 1]")
        ->check(CLI::Range(0.01, 3600.0));
    cmd->add_flag("--quantize", o->quantize, "KHR_mesh_quantization: int16 attributes [default: false]");
    cmd->add_flag("--no-normals", o->no_normals, "write neither normals nor normal deltas [default: write them]");
    cmd->add_option("--fields", o->fields,
                    "which fields become morph targets: emotion, muscle, action_unit, blendshape [default: emotion]")
        ->check(CLI::IsMember({"emotion", "muscle", "action_unit", "blendshape"}));
    cmd->callback([o, &context] {
        context.action = [o, &context] {
            std::string out = o->out;
            if (out.empty()) {
                out = o->file;
                const size_t dot = out.rfind('.');
                const size_t slash = out.rfind('/');
                if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) out.resize(dot);
                out += ".glb";
            }
            if (!has_extension(out, {".glb", ".gltf"}))
                throw Error(ErrorKind::Usage, describe("", "--out", "must end in .glb or .gltf", out));
            require_input(o->file, "file");
            AvatarExportOptions ao;
            ao.kind = o->fields == "muscle" ? MIMIK_FIELD_MUSCLE
                      : o->fields == "action_unit" ? MIMIK_FIELD_ACTION_UNIT
                      : o->fields == "blendshape"  ? MIMIK_FIELD_BLENDSHAPE
                                                   : MIMIK_FIELD_EMOTION;
            {
                // An export that would write none of the requested fields is an error.
                const LoadedAvatar avatar(o->file);
                if (mimik_field_count(avatar.get(), ao.kind) == 0) {
                    std::string has;
                    for (const auto& [kind, name] : {std::pair<mimik_field_kind, const char*>{MIMIK_FIELD_EMOTION, "emotion"},
                                                     {MIMIK_FIELD_MUSCLE, "muscle"},
                                                     {MIMIK_FIELD_ACTION_UNIT, "action_unit"},
                                                     {MIMIK_FIELD_BLENDSHAPE, "blendshape"}})
                        if (mimik_field_count(avatar.get(), kind) > 0)
                            has += std::string(has.empty() ? "" : ", ") + name + " (" +
                                   std::to_string(mimik_field_count(avatar.get(), kind)) + ")";
                    throw Error(ErrorKind::Usage,
                                describe(o->file, "--fields", "the file has no " + o->fields + " fields (it has: " +
                                                                  (has.empty() ? "none" : has) + ")",
                                         o->fields));
                }
            }
            // Like render's name check, a usage error leaves no folder behind: the
            // folder is made once the request is known to be valid, before the export.
            prepare_output_file(out);
            ao.normals = !o->no_normals;
            GltfOptions go;
            go.animate = o->animate;
            go.seconds_per_target = o->seconds;
            go.quantize = o->quantize;
            const GltfReport r = export_mimik_file(o->file, out, ao, go);
            if (!context.quiet) {
                std::printf("wrote %s: %s, %s nodes, %s triangles, %d morph targets%s%s%s\n", out.c_str(),
                            format_bytes(r.bytes).c_str(), format_count(r.nodes).c_str(),
                            format_count(r.triangles).c_str(), r.targets, r.textured ? ", textured" : "",
                            r.animated ? ", animated" : "", r.quantized ? ", quantized" : "");
                if (r.quantized)
                    std::printf("  largest quantisation error %.4f mm\n", r.max_quantization_error_mm);
            }
        };
    });
}

}  // namespace mimik
