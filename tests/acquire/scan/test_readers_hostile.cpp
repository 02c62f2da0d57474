// The scan readers on hostile bytes (issue 14): every case the issue found
// (a glTF accessor count of 2^62 + 1 on a 36-byte buffer, a node used twice as
// a child 40 levels deep, `vt nan nan`, a PLY element of 9e18 items, an OBJ cut
// off mid-line), each answered with Error(Input) naming the file and the place,
// or a warning, and quickly. Run under ASan/UBSan in CI (.ci/run), which also
// proves the absence of out-of-bounds reads; the fuzz harnesses go further.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "acquire/scan/load_landmarks.hpp"
#include "acquire/scan/read_mesh_file.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "scan_test_util.hpp"

#include <chrono>
#include <filesystem>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace mimik;

namespace {

std::vector<uint8_t> bytes_of(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

// The message of the Error(Input) f throws; fails the test for anything else.
std::string input_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        CHECK(e.kind() == ErrorKind::Input);
        return e.what();
    }
    FAIL("no error");
    return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A glTF with one triangle mesh (3 float positions, 36 bytes in a data URI),
// the accessor's count and the node list given.
std::string gltf(const std::string& count, const std::string& nodes, const std::string& scene_nodes) {
    return R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" +
           count + R"(, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": )" +
           nodes + R"(, "scenes": [{"nodes": )" + scene_nodes + R"(}], "scene": 0})";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("glTF: a valid one-triangle file reads") {
    const ScanMesh m = parse_gltf(bytes_of(gltf("3", R"([{"mesh": 0}])", "[0]")), "tri.gltf", test::temp_dir());
    CHECK(m.V.rows() == 3);
    CHECK(m.F.rows() == 1);
    CHECK(m.V(1, 0) == 1.0);  // (1, 0, 0)
    CHECK(m.V(2, 1) == 1.0);  // (0, 1, 0)
}

TEST_CASE("glTF: an accessor count of 2^62 + 1 on a 36-byte buffer is an error, not an over-read") {
    const std::string e = input_error([] {
        parse_gltf(bytes_of(gltf("4611686018427387905", R"([{"mesh": 0}])", "[0]")), "big.gltf", test::temp_dir());
    });
    CHECK(contains(e, "big.gltf"));
    CHECK(contains(e, "4611686018427387905"));
    // One element too many (4 x 12 bytes > 36) is caught the same way.
    CHECK(contains(input_error([] { parse_gltf(bytes_of(gltf("4", R"([{"mesh": 0}])", "[0]")), "four.gltf", test::temp_dir()); }),
                   "count"));
}

TEST_CASE("glTF: a node used twice as a child, 40 levels deep, is rejected at once") {
    // node i has node i + 1 twice among its children: 2^40 paths to the mesh.
    std::string nodes = "[";
    for (int i = 0; i < 40; ++i) nodes += "{\"children\": [" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]},";
    nodes += "{\"mesh\": 0}]";
    const auto t0 = std::chrono::steady_clock::now();
    const std::string e = input_error([&] { parse_gltf(bytes_of(gltf("3", nodes, "[0]")), "dag.gltf", test::temp_dir()); });
    CHECK(seconds_since(t0) < 10.0);  // was 177 s and out of memory
    CHECK(contains(e, "reached twice"));
    CHECK(contains(e, "nodes[40]"));  // the mesh node, on the second path to it
}

TEST_CASE("glTF: a cycle and a node listed twice in the scene are errors; a deep chain is fine") {
    CHECK(contains(input_error([] {
                       parse_gltf(bytes_of(gltf("3", R"([{"children": [1]}, {"children": [0], "mesh": 0}])", "[0]")), "cycle.gltf",
                                  test::temp_dir());
                   }),
                   "reached twice"));
    CHECK(contains(input_error([] {
                       parse_gltf(bytes_of(gltf("3", R"([{"mesh": 0}])", "[0, 0]")), "twice.gltf", test::temp_dir());
                   }),
                   "reached twice"));
    // 5000 levels: the walk uses no recursion (the old depth limit was 64).
    std::string nodes = "[";
    for (int i = 0; i < 5000; ++i) nodes += "{\"children\": [" + std::to_string(i + 1) + "]},";
    nodes += "{\"mesh\": 0, \"translation\": [0, 0, 5]}]";
    const ScanMesh m = parse_gltf(bytes_of(gltf("3", nodes, "[0]")), "chain.gltf", test::temp_dir());
    CHECK(m.F.rows() == 1);
    CHECK(m.V(0, 2) == 5.0);
    // Two nodes instancing one mesh: both instances, once each.
    const ScanMesh two = parse_gltf(bytes_of(gltf("3", R"([{"mesh": 0}, {"mesh": 0, "translation": [1, 0, 0]}])", "[0, 1]")),
                                    "two.gltf", test::temp_dir());
    CHECK(two.F.rows() == 2);
}

TEST_CASE("glTF: external buffers must be regular files") {
    const std::string t = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36, "uri": "/dev/zero"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    CHECK(contains(input_error([&] { parse_gltf(bytes_of(t), "dev.gltf", test::temp_dir()); }), "dev.gltf"));
}

TEST_CASE("OBJ: vt nan nan is rejected with file and line") {
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt nan nan\nvt 1 1\nf 1/1 2/2 3/3\n";
    const std::string e = input_error([&] { parse_obj(bytes_of(obj), "nan.obj"); });
    CHECK(contains(e, "nan.obj: line 5"));
    CHECK(contains(e, "non-finite texture coordinate"));
    CHECK(contains(input_error([&] { parse_obj(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 1e999 0\nf 1/1 2/1 3/1\n"), "inf.obj"); }),
                   "inf.obj: line 4"));
}

TEST_CASE("OBJ: a file cut off in the middle of a line is reported") {
    const std::string whole = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
    std::vector<std::string> warnings;
    parse_obj(bytes_of(whole), "whole.obj", nullptr, &warnings);
    CHECK(warnings.empty());
    // Cut inside the last coordinate of line 4: "v 1 1 0" -> "v 1 1" is an error,
    // "v 1 1 0.5" -> "v 1 1 0." parses but is flagged.
    const std::string cut = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1 1 0.";
    parse_obj(bytes_of(cut), "cut.obj", nullptr, &warnings);
    REQUIRE(warnings.size() == 1);
    CHECK(contains(warnings[0], "cut.obj: line 5"));
    CHECK(contains(warnings[0], "cut off"));
    CHECK(contains(input_error([&] { parse_obj(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1 1"), "cut2.obj"); }),
                   "cut2.obj: line 5"));
}

TEST_CASE("PLY: declared counts are checked against the file's size") {
    const std::string head = "ply\nformat binary_little_endian 1.0\n";
    // 9e18 vertices of 12 bytes in a file of a few bytes: an error at once.
    const std::string big = head + "element vertex 9000000000000000000\nproperty float x\nproperty float y\nproperty float z\n"
                                   "end_header\n" + std::string(24, '\0');
    auto t0 = std::chrono::steady_clock::now();
    const std::string e = input_error([&] { parse_ply(bytes_of(big), "big.ply"); });
    CHECK(seconds_since(t0) < 10.0);
    CHECK(contains(e, "big.ply: element vertex"));
    CHECK(contains(e, "9000000000000000000"));
    // An element of 9e18 items without properties holds no bytes: skipped, not looped over (was a hang).
    std::string tri;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) tri.append(reinterpret_cast<const char*>(&f), 4);
    const uint8_t three = 3;
    const int32_t idx[3] = {0, 1, 2};
    const std::string empty_elem = head + "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                          "element nothing 9000000000000000000\n"
                                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
                                   tri + std::string(reinterpret_cast<const char*>(&three), 1) +
                                   std::string(reinterpret_cast<const char*>(idx), 12);
    t0 = std::chrono::steady_clock::now();
    const ScanMesh m = parse_ply(bytes_of(empty_elem), "empty.ply");
    CHECK(seconds_since(t0) < 10.0);
    CHECK(m.F.rows() == 1);
    // A list longer than the rest of the file.
    const std::string long_list = head + "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                         "element face 1\nproperty list uint int vertex_indices\nend_header\n" + tri +
                                  std::string("\xff\xff\xff\x0f", 4) + std::string(12, '\0');
    CHECK(contains(input_error([&] { parse_ply(bytes_of(long_list), "list.ply"); }), "list.ply"));
    // ASCII: a count beyond the bytes, and a non-finite texture coordinate.
    CHECK(contains(input_error([&] {
                       parse_ply(bytes_of("ply\nformat ascii 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
                                          "property float z\nend_header\n0 0 0\n"),
                                 "ascii.ply");
                   }),
                   "declares 100 items"));
    CHECK(contains(input_error([&] {
                       parse_ply(bytes_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                                          "property list uchar int vertex_indices\nend_header\n"
                                          "0 0 0 0 0\n1 0 0 nan 0\n0 1 0 1 1\n3 0 1 2\n"),
                                 "uv.ply");
                   }),
                   "non-finite texture coordinate"));
}

TEST_CASE("STL: a facet count beyond the file is not binary STL") {
    std::string stl(84, '\0');
    const uint32_t n = 0xffffffffu;
    std::memcpy(&stl[80], &n, 4);
    CHECK(contains(input_error([&] { parse_stl(bytes_of(stl), "count.stl"); }), "count.stl"));
}

TEST_CASE("landmarks: a number out of range names the file and the field") {
    const std::string p = test::temp_dir() + "/big.json";
    write_file_atomic(p, std::string(R"({"nose_tip": [0, 1e999, 0]})"));
    const std::string e = input_error([&] { load_landmarks(p); });
    CHECK(contains(e, p + ": nose_tip[1]: number out of range"));
    CHECK(contains(e, "1e999"));
}

TEST_CASE("every seed of the fuzz corpus is a valid scan for its reader") {
    // The seeds are worth their bytes only if they reach the end of a reader.
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(MIMIK_SCAN_FUZZ_CORPUS)) {
        const std::string p = e.path().string(), ext = e.path().extension().string();
        // Past findings (finding_*) are hostile inputs, not seeds: scan.fuzz_corpus
        // replays them through the harness's contract check.
        if (e.path().filename().string().rfind("finding_", 0) == 0) continue;
        CAPTURE(p);
        const std::vector<uint8_t> b = read_file(p);
        ScanMesh m;
        if (ext == ".obj") m = parse_obj(b, p);
        else if (ext == ".ply") m = parse_ply(b, p);
        else if (ext == ".stl") m = parse_stl(b, p);
        else m = parse_gltf(b, p, test::temp_dir());
        CHECK(m.F.rows() >= 1);
        if (p.find("textured") != std::string::npos) CHECK(m.texture.width == 2);
        ++n;
    }
    CHECK(n >= 8);
}
