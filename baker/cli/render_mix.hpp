#pragma once
// Renders a weighted mix of a loaded avatar's emotions through the C runtime
// (mimik_blend) and the OSMesa renderer, into an RGB Image.

#include "core/image.hpp"

#include <mimik.h>
#include <mimik_render.h>

#include <string>
#include <vector>

namespace mimik {

struct RenderView {
    int width = 512;            // pixels
    int height = 512;           // pixels
    float yaw_degrees = 0;      // turn toward the subject's left (+x)
    mimik_normals normals = MIMIK_NORMALS_RECOMPUTE;
    bool wireframe = false;
    float background[3] = {0.94f, 0.94f, 0.94f};
};

class MixRenderer {
public:
    // Creates a renderer of view's size for avatar (kept, not owned). Throws
    // Error(Internal) if no OSMesa context can be made.
    MixRenderer(const mimik_avatar* avatar, const RenderView& view);
    ~MixRenderer();
    MixRenderer(const MixRenderer&) = delete;
    MixRenderer& operator=(const MixRenderer&) = delete;

    // weights: one per emotion (mimik_emotion_count). The camera frames the
    // rest mesh's bounds, so every mix of one avatar is framed alike.
    Image render(const std::vector<float>& weights, float yaw_degrees);
    Image render(const std::vector<float>& weights) { return render(weights, view_.yaw_degrees); }
    // Any fields of any kinds (emotions, action units, blendshapes, muscles).
    Image render(const std::vector<mimik_term>& terms, float yaw_degrees);
    Image render(const std::vector<mimik_term>& terms) { return render(terms, view_.yaw_degrees); }

private:
    Image draw(float yaw_degrees);  // the blended positions_ and normals_, lit and framed

    const mimik_avatar* avatar_;
    RenderView view_;
    mimik_renderer* renderer_ = nullptr;
    std::vector<float> positions_, normals_;
    std::vector<uint8_t> rgba_;
};

// "happiness=0.7,AU26=1,jawOpen=0.5" -> one term per named field of avatar:
// each name is looked up among the emotions, then the action units, the
// blendshapes and the muscles (whichever the file stores). Throws
// Error(Usage) naming the flag and the bad entry, listing the emotions and
// how many fields of the other kinds the file has.
std::vector<mimik_term> parse_weights(const mimik_avatar* avatar, const std::string& spec);

// "640x480" -> width, height. Throws Error(Usage) naming flag and value.
void parse_size(const std::string& spec, const std::string& flag, int& width, int& height);

}  // namespace mimik
