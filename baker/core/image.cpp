#include "core/image.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cmath>

#include "mimik_png.h"

#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>

namespace mimik {

Image read_image(const std::string& path, int channels) {
    const std::vector<uint8_t> bytes = read_file(path);
    return decode_image(bytes.data(), bytes.size(), channels, path);
}

namespace {

// A PNG's empty IDAT chunks, dropped. They carry no image data (the zlib stream
// is the concatenation of every IDAT's bytes), but stb_image copies an empty
// chunk into its not yet allocated buffer (memcpy from a null pointer, which
// UBSan reports). The chunks are walked as far as they parse; what follows
// (a truncated chunk, trailing bytes) is kept as is for stb_image to judge.
// Returns false, leaving `out` alone, when the bytes are not a PNG or hold no
// empty IDAT: stb_image reads them unchanged.
bool without_empty_idat(const uint8_t* bytes, size_t size, std::vector<uint8_t>& out) {
    static const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (size < 8 || !std::equal(signature, signature + 8, bytes)) return false;
    bool found = false;
    size_t at = 8;
    // stb_image acts on a chunk once its 8-byte header is read (an empty IDAT
    // before its CRC, even at the very end of the bytes).
    while (at + 8 <= size) {
        const size_t length = size_t(bytes[at]) << 24 | size_t(bytes[at + 1]) << 16 | size_t(bytes[at + 2]) << 8 | bytes[at + 3];
        if (length > size - at - 8) break;  // data cut short: stb_image judges the rest
        const size_t end = std::min(size, at + 12 + length);  // the CRC may be cut short
        const bool empty_idat = length == 0 && std::equal(bytes + at + 4, bytes + at + 8, "IDAT");
        if (empty_idat && !found) {
            out.assign(bytes, bytes + at);
            found = true;
        } else if (found && !empty_idat) {
            out.insert(out.end(), bytes + at, bytes + end);
        }
        at = end;
    }
    if (found) out.insert(out.end(), bytes + at, bytes + size);
    return found;
}

}  // namespace

Image decode_image(const uint8_t* bytes, size_t size, int channels, const std::string& name) {
    if (size > size_t(INT32_MAX)) fail_input(name, "", "image file larger than 2 GiB", std::to_string(size));
    std::vector<uint8_t> cleaned;
    if (without_empty_idat(bytes, size, cleaned)) {
        bytes = cleaned.data();
        size = cleaned.size();
    }
    int w = 0, h = 0, c = 0;
    if (!stbi_info_from_memory(bytes, int(size), &w, &h, &c))
        fail_input(name, "", std::string("cannot read image: ") + stbi_failure_reason());
    if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide || (long long)w * h > kMaxImagePixels)
        fail_input(name, "size", "image larger than 16384 x 16384 pixels",
                   std::to_string(w) + " x " + std::to_string(h));
    unsigned char* data = stbi_load_from_memory(bytes, int(size), &w, &h, &c, channels);
    if (!data) fail_input(name, "", std::string("cannot read image: ") + stbi_failure_reason());
    Image img;
    img.width = w;
    img.height = h;
    img.channels = channels ? channels : c;
    img.pixels.assign(data, data + size_t(w) * h * img.channels);
    stbi_image_free(data);
    return img;
}

namespace {
void append_bytes(void* context, const void* data, size_t size) {
    auto* out = static_cast<std::vector<uint8_t>*>(context);
    const auto* p = static_cast<const uint8_t*>(data);
    out->insert(out->end(), p, p + size);
}
}  // namespace

// mimik's one PNG writer (runtime/png), shared with the renderer and the editor.
std::vector<uint8_t> encode_png(const Image& image) {
    std::vector<uint8_t> out;
    if (image.empty() || (image.channels != 1 && image.channels != 3 && image.channels != 4) ||
        mimik_encode_png(image.pixels.data(), uint32_t(image.width), uint32_t(image.height),
                         uint32_t(image.channels), append_bytes, &out) != MIMIK_SUCCESS)
        throw Error(ErrorKind::Internal, "PNG encoding failed (" + std::to_string(image.width) + " x " +
                                             std::to_string(image.height) + " x " +
                                             std::to_string(image.channels) + ")");
    return out;
}

void write_png(const std::string& path, const Image& image) {
    write_file_atomic(path, encode_png(image));
}


Image compose_grid(const std::vector<Image>& images, int columns, uint8_t background) {
    if (images.empty() || columns <= 0) return {};
    int cw = 0, ch = 0;
    const int c = images[0].channels;
    for (const Image& im : images) {
        if (im.channels != c) throw Error(ErrorKind::Internal, "compose_grid: mixed channels");
        cw = std::max(cw, im.width);
        ch = std::max(ch, im.height);
    }
    const int rows = (int(images.size()) + columns - 1) / columns;
    Image out(cw * columns, ch * rows, c, background);
    for (size_t i = 0; i < images.size(); ++i) {
        const int ox = int(i % columns) * cw, oy = int(i / columns) * ch;
        const Image& im = images[i];
        for (int y = 0; y < im.height; ++y)
            std::copy(im.at(0, y), im.at(0, y) + size_t(im.width) * c, out.at(ox, oy + y));
    }
    return out;
}

void colormap(double t, uint8_t rgb[3]) {
    // Piecewise-linear approximation of viridis.
    static const double k[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98},
                                   {253, 231, 37}};
    if (!(t >= 0)) t = 0;
    if (t > 1) t = 1;
    const double s = t * 4;
    const int i = std::min(3, int(s));
    const double f = s - i;
    for (int j = 0; j < 3; ++j)
        rgb[j] = uint8_t(std::lround(k[i][j] + f * (k[i + 1][j] - k[i][j])));
}

}  // namespace mimik
