// decode_image: a PNG with empty IDAT chunks (legal, no data) decodes to the
// same pixels as without them; the bytes stb_image would otherwise copy from a
// null pointer (a fuzzing finding) never reach it. number_text: any double,
// however far outside an integer's range, prints as text that reads back.
#include "core/error.hpp"
#include "core/image.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

// The PNG's chunks with an empty IDAT inserted before every IDAT chunk.
std::vector<uint8_t> with_empty_idats(const std::vector<uint8_t>& png) {
    std::vector<uint8_t> out(png.begin(), png.begin() + 8);
    const uint8_t empty[12] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
    for (size_t at = 8; at + 12 <= png.size();) {
        const size_t length = size_t(png[at]) << 24 | size_t(png[at + 1]) << 16 | size_t(png[at + 2]) << 8 | png[at + 3];
        if (std::string(png.begin() + long(at) + 4, png.begin() + long(at) + 8) == "IDAT")
            out.insert(out.end(), empty, empty + 12);
        out.insert(out.end(), png.begin() + long(at), png.begin() + long(at + 12 + length));
        at += 12 + length;
    }
    return out;
}

}  // namespace

TEST_SUITE("image") {
    TEST_CASE("empty IDAT chunks change nothing") {
        mimik::Image image;
        image.width = 3;
        image.height = 2;
        image.channels = 3;
        for (int i = 0; i < 18; ++i) image.pixels.push_back(uint8_t(i * 14));
        const std::vector<uint8_t> png = mimik::encode_png(image);
        const std::vector<uint8_t> padded = with_empty_idats(png);
        REQUIRE(padded.size() > png.size());
        const mimik::Image a = mimik::decode_image(png.data(), png.size(), 3, "plain.png");
        const mimik::Image b = mimik::decode_image(padded.data(), padded.size(), 3, "padded.png");
        CHECK(a.pixels == image.pixels);
        CHECK(b.pixels == image.pixels);
        // Cut inside the image data: still a clear error, not a crash.
        CHECK_THROWS_AS(mimik::decode_image(padded.data(), padded.size() - 20, 3, "cut.png"), mimik::Error);
        // Cut right after an empty IDAT's header (no CRC, no data after it: the
        // scan fuzzer's second finding): an error, the empty chunk never reaches
        // stb_image.
        std::vector<uint8_t> cut(png.begin(), png.begin() + 33);
        const uint8_t header[8] = {0, 0, 0, 0, 'I', 'D', 'A', 'T'};
        cut.insert(cut.end(), header, header + 8);
        cut.push_back(0x78);
        CHECK_THROWS_AS(mimik::decode_image(cut.data(), cut.size(), 3, "cut_idat.png"), mimik::Error);
    }

    TEST_CASE("number_text") {
        CHECK(mimik::number_text(3) == "3");
        CHECK(mimik::number_text(2.5) == "2.5");
        CHECK(mimik::number_text(3e44) == "3e+44");
        CHECK(mimik::number_text(-1e300) == "-1e+300");
        CHECK(mimik::number_text(std::numeric_limits<double>::quiet_NaN()) == "nan");
        CHECK(mimik::number_text(-std::numeric_limits<double>::infinity()) == "-inf");
    }
}
