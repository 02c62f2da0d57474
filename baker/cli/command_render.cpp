#include "cli/cli_context.hpp"
#include "cli/loaded_avatar.hpp"
#include "cli/output_paths.hpp"
#include "cli/render_mix.hpp"
#include "core/error.hpp"

#include <cstdio>
#include <memory>

namespace mimik {

void register_render_command(CLI::App& app, CliContext& context) {
    struct Options {
        std::string file;
        std::string weights;
        std::string out = "render.png";
        float yaw = 0;
        std::string size = "512x512";
        std::string normals = "recompute";
        bool wireframe = false;
    };
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "render", "Render a PNG of any mix of a .mimik file's fields (emotions, action units, blendshapes), e.g.\n"
                  "  mimik-bake render head.mimik --weights happiness=0.7,surprise=0.3 --out mix.png");
    cmd->add_option("file", o->file, "the .mimik file")->required();
    cmd->add_option("-w,--weights", o->weights,
                    "NAME=WEIGHT,... per field: an emotion, an action unit (AU27), a blendshape (jawOpen) "
                    "or a stored muscle; unnamed fields are 0 [default: neutral]");
    cmd->add_option("-o,--out", o->out, "output PNG (the name must end in .png) [default: render.png]");
    cmd->add_option("--yaw", o->yaw, "turn the view toward the subject's left (degrees) [default: 0]");
    cmd->add_option("--size", o->size, "image size WIDTHxHEIGHT (pixels) [default: 512x512]");
    cmd->add_option("--normals", o->normals, "recompute, or blend the stored normal deltas [default: recompute]")
        ->check(CLI::IsMember({"recompute", "blend"}));
    cmd->add_flag("--wireframe", o->wireframe, "draw the triangle edges [default: false]");
    cmd->callback([o, &context] {
        context.action = [o, &context] {
            RenderView view;
            parse_size(o->size, "--size", view.width, view.height);
            if (!has_extension(o->out, {".png"}))
                throw Error(ErrorKind::Usage, describe("", "--out", "render writes PNG: the name must end in .png",
                                                       o->out));
            require_input(o->file, "file");
            view.yaw_degrees = o->yaw;
            view.wireframe = o->wireframe;
            view.normals = o->normals == "blend" ? MIMIK_NORMALS_BLEND : MIMIK_NORMALS_RECOMPUTE;
            const LoadedAvatar avatar(o->file);
            const std::vector<mimik_term> w = parse_weights(avatar.get(), o->weights);
            // The folder once the weights are known to be valid: a usage error leaves none behind.
            prepare_output_file(o->out);
            MixRenderer renderer(avatar.get(), view);
            write_png(o->out, renderer.render(w));
            if (!context.quiet) std::printf("wrote %s (%d x %d)\n", o->out.c_str(), view.width, view.height);
        };
    });
}

}  // namespace mimik
