// mimik-bake end to end: help of every subcommand, exit codes per error class
// with messages naming the file / field / value, inspect on a known file,
// render (pixels change with the weights), the JSON config, the demo writing
// every file, and an interrupted bake leaving no partial file.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "cli/bake_config.hpp"
#include "cli/console_progress.hpp"
#include "cli/interrupt_cleanup.hpp"
#include "core/atomic_file.hpp"
#include "core/image.hpp"
#include "test_face.hpp"
#include "write/mimik_writer.hpp"

#include <mimik.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

const std::string kBake = MIMIK_BAKE_EXE;

struct Run {
    int code = -1;
    std::string out;  // stdout and stderr
};

Run run(const std::string& args) {
    Run r;
    const std::string cmd = kBake + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

fs::path temp_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("mimik-cli-test-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A known file: the analytic test face through the real writer.
std::string known_file(const fs::path& dir) {
    const std::string path = (dir / "known.mimik").string();
    mimik::WriteOptions o;
    o.encoding = mimik::FieldEncoding::Int16;
    o.block_size = 64;
    mimik::write_mimik(path, mimik::test_face(20, 16), o);
    return path;
}

// The known face with an action unit and a blendshape (copies of surprise).
std::string known_file_with_units(const fs::path& dir) {
    const std::string path = (dir / "known_units.mimik").string();
    mimik::MimikAsset a = mimik::test_face(20, 16);
    mimik::AssetField au = a.fields.front(), shape = a.fields.front();
    au.kind = MIMIK_FIELD_ACTION_UNIT;
    au.name = "AU26";
    shape.kind = MIMIK_FIELD_BLENDSHAPE;
    shape.name = "jawOpen";
    a.fields.push_back(au);
    a.fields.push_back(shape);
    mimik::WriteOptions o;
    o.encoding = mimik::FieldEncoding::Int16;
    o.block_size = 64;
    mimik::write_mimik(path, a, o);
    return path;
}

std::vector<std::string> temporaries(const fs::path& dir) {
    std::vector<std::string> t;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (contains(e.path().filename().string(), ".tmp-")) t.push_back(e.path().string());
    return t;
}

}  // namespace

TEST_CASE("cli.help: every subcommand documents its flags") {
    const Run top = run("--help");
    CHECK(top.code == 0);
    for (const char* sub : {"demo", "phantom", "bake", "inspect", "render", "export"}) CHECK(contains(top.out, sub));
    struct Expect {
        const char* sub;
        std::vector<const char*> flags;
    };
    const std::vector<Expect> expect = {
        {"demo", {"--out", "--nodes", "--size", "[default: mimik-demo]"}},
        {"phantom", {"--out"}},
        {"bake", {"--config", "--ct", "--scan", "--phantom", "--max-error-mm", "--no-sparse",
                  "--block-size", "--glb", "--previews", "[default: 0.01]"}},
        {"inspect", {"--json"}},
        {"render", {"--weights", "--out", "--yaw", "--size", "[default: render.png]"}},
        {"export", {"--out", "--animate", "--quantize", "--no-normals"}},
    };
    for (const Expect& e : expect) {
        const Run r = run(std::string(e.sub) + " --help");
        INFO(e.sub << ":\n" << r.out);
        CHECK(r.code == 0);
        for (const char* f : e.flags) CHECK(contains(r.out, f));
    }
}

TEST_CASE("cli.usage_errors: bad flags and values exit 2 with a message") {
    Run r = run("demo --bogus");
    CHECK(r.code == 2);
    CHECK(contains(r.out, "--bogus"));
    r = run("");
    CHECK(r.code == 2);
    r = run("render x.mimik --size 12by4");
    CHECK(r.code == 2);
    CHECK(contains(r.out, "--size"));
    r = run("bake --phantom --encoding int8");
    CHECK(r.code == 2);
    CHECK(contains(r.out, "encoding"));
    CHECK(contains(r.out, "int8"));
    r = run("bake --phantom --scan face.obj");
    CHECK(r.code == 2);
    CHECK(contains(r.out, "exactly one input"));

    const fs::path d = temp_dir("usage");
    const std::string file = known_file(d);
    r = run("render " + file + " --weights joy=1 --out " + (d / "new" / "x.png").string());
    CHECK(r.code == 2);
    CHECK(contains(r.out, "joy"));
    CHECK(contains(r.out, "happiness"));  // lists what the file has
    CHECK(!fs::exists(d / "new"));         // no output, not even its folder
    r = run("render " + file + " --weights happiness=lots");
    CHECK(r.code == 2);
    CHECK(contains(r.out, "lots"));
    r = run("render " + file + " --weights happiness=0.5,surprise=0.2,happiness=0.7 --out " + (d / "x.png").string());
    CHECK(r.code == 2);
    CHECK(contains(r.out, "--weights: field named twice (got happiness)"));
    // Any stored field, of any kind: an action unit and a blendshape with an emotion.
    const std::string units = known_file_with_units(d), au = (d / "au.png").string();
    CHECK(run("render " + units + " --weights AU26=1,jawOpen=0.5,happiness=0.2 --out " + au + " --size 64x64").code == 0);
    CHECK(fs::exists(au));
    r = run("render " + units + " --weights AU26=1,AU26=0.5 --out " + (d / "x.png").string());
    CHECK(r.code == 2);
    CHECK(contains(r.out, "field named twice (got AU26)"));
    r = run("render " + units + " --weights AU99=1 --out " + (d / "x.png").string());
    CHECK(r.code == 2);
    CHECK(contains(r.out, "1 action units; 1 blendshapes"));
    r = run("render " + file + " --out " + (d / "x.jpg").string());
    CHECK(r.code == 2);
    CHECK(contains(r.out, "--out: render writes PNG: the name must end in .png (got " + (d / "x.jpg").string()));
    CHECK(!fs::exists(d / "x.jpg"));
    r = run("export " + file + " --fields muscle --out " + (d / "new" / "m.glb").string());
    CHECK(r.code == 2);
    CHECK(contains(r.out, "no muscle fields (it has: emotion (6))"));
    CHECK(!fs::exists(d / "new"));  // no output, not even its folder
    fs::remove_all(d);
}

TEST_CASE("cli.config_file: validated with file, key and value; flags override it") {
    const fs::path d = temp_dir("config");
    auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream((d / name).string()) << text;
        return (d / name).string();
    };
    std::string cfg = write("unknown.json", R"({"phantom": true, "max_eror_mm": 0.1})");
    Run r = run("bake --config " + cfg);
    CHECK(r.code == 2);
    CHECK(contains(r.out, cfg));
    CHECK(contains(r.out, "max_eror_mm"));
    cfg = write("type.json", R"({"phantom": true, "block_size": "big"})");
    r = run("bake --config " + cfg);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "block_size"));
    CHECK(contains(r.out, "\"big\""));
    cfg = write("range.json", R"({"phantom": true, "max_error_mm": -1})");
    r = run("bake --config " + cfg);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "max_error_mm"));
    CHECK(contains(r.out, "-1"));
    cfg = write("syntax.json", R"({"phantom": true,)");
    r = run("bake --config " + cfg);
    CHECK(r.code == 3);  // an unreadable input file
    CHECK(contains(r.out, cfg));
    r = run("bake --config " + (d / "absent.json").string());
    CHECK(r.code == 3);
    CHECK(contains(r.out, "absent.json"));
    fs::remove_all(d);
}

TEST_CASE("cli.config_override: flags override the config file in a real bake") {
    const fs::path d = temp_dir("override");
    const std::string cfg = (d / "override.json").string();
    std::ofstream(cfg) << R"({"phantom": true, "phantom_voxel_mm": 2.5, "phantom_slice_mm": 3,
                              "nodes": 1200, "encoding": "int8", "out": "x.mimik"})";
    // The file's bad encoding and output are never used: the flags win.
    const Run r = run("bake --config " + cfg + " --encoding float32 --out " + (d / "o.mimik").string() + " -q");
    INFO(r.out);
    CHECK(r.code == 0);
    CHECK(fs::exists(d / "o.mimik"));
    CHECK(!fs::exists(d / "x.mimik"));  // the config's out, relative to the config's folder
    CHECK(!fs::exists("x.mimik"));
    mimik_avatar* a = nullptr;
    REQUIRE(mimik_load_file((d / "o.mimik").c_str(), nullptr, &a) == MIMIK_SUCCESS);
    mimik_field_info info{};
    REQUIRE(mimik_field_info_get(a, MIMIK_FIELD_EMOTION, 0, &info) == MIMIK_SUCCESS);
    CHECK(info.encoding == MIMIK_ENCODING_FLOAT32);
    // The config's 1200 face nodes, not the default 8000: with the back of the head
    // (rigid, decimated to the face's error), the eyeballs and the mouth the file
    // has 2 652 nodes at this coarse setting; the default would give over 8 000.
    CHECK(mimik_node_count(a) > 600);
    CHECK(mimik_node_count(a) < 4800);
    mimik_free(a);
    fs::remove_all(d);
}

TEST_CASE("cli.maps: --previews writes the maps a bake used; passed back they bake the same file") {
    const fs::path d = temp_dir("maps");
    const std::string small = "--phantom --phantom-voxel-mm 2.5 --phantom-slice-mm 3 --nodes 1200 "
                              "--no-action-unit-fields --no-blendshape-fields --preview-width 64 --preview-height 64 -q";
    const Run r1 = run("bake " + small + " --out " + (d / "a.mimik").string() + " --previews " + (d / "p1").string());
    INFO(r1.out);
    REQUIRE(r1.code == 0);
    const char* maps[] = {"alpha_map.png", "beta_map.png", "rigid_map.png", "alpha_tensor_map.png",
                          "beta_tensor_map.png"};
    for (const char* m : maps) CHECK(fs::exists(d / "p1" / m));
    std::ifstream in(d / "p1" / "maps.json");
    const nlohmann::json sidecar = nlohmann::json::parse(in);
    CHECK(sidecar["format"] == "mimik head maps");
    CHECK(sidecar["anisotropic"] == true);
    const mimik::Image alpha = mimik::read_image((d / "p1" / "alpha_tensor_map.png").string());
    CHECK(alpha.width == sidecar["grid"]["cols"].get<int>());
    CHECK(alpha.height == sidecar["grid"]["rows"].get<int>());
    // The command that bakes it again, with absolute paths.
    std::vector<std::string> cmd = sidecar["bake"].get<std::vector<std::string>>();
    REQUIRE(cmd.size() > 2);
    CHECK(cmd[0] == "mimik-bake");
    CHECK(cmd[1] == "bake");
    CHECK(std::find(cmd.begin(), cmd.end(), "--phantom") != cmd.end());
    const auto out_flag = std::find(cmd.begin(), cmd.end(), "--out");
    REQUIRE(out_flag != cmd.end());
    CHECK(fs::path(*(out_flag + 1)).is_absolute());
    // Passed back: the maps written again are the same bytes, and a bake from
    // those is the same file.
    auto with_maps = [&](const fs::path& from) {
        std::string a;
        for (const char* m : maps) {
            std::string flag = std::string("--") + m;
            flag = flag.substr(0, flag.size() - 4);  // drop ".png"
            for (char& ch : flag)
                if (ch == '_') ch = '-';
            a += " " + flag + " " + (from / m).string();
        }
        return a;
    };
    const Run r2 = run("bake " + small + with_maps(d / "p1") + " --out " + (d / "b.mimik").string() + " --previews " +
                       (d / "p2").string());
    INFO(r2.out);
    REQUIRE(r2.code == 0);
    for (const char* m : maps) {
        INFO(m);
        CHECK(mimik::read_file((d / "p1" / m).string()) == mimik::read_file((d / "p2" / m).string()));
    }
    const Run r3 = run("bake " + small + with_maps(d / "p2") + " --out " + (d / "c.mimik").string() + " --previews " +
                       (d / "p3").string());
    REQUIRE(r3.code == 0);
    CHECK(mimik::read_file((d / "b.mimik").string()) == mimik::read_file((d / "c.mimik").string()));
    // An indefinite tensor pixel is an input error naming the file, before any work.
    mimik::Image bad(4, 3, 3, 128);
    bad.at(1, 1)[0] = 5;
    bad.at(1, 1)[1] = 255;
    bad.at(1, 1)[2] = 5;
    mimik::write_png((d / "bad.png").string(), bad);
    const Run r4 = run("bake --phantom --alpha-tensor-map " + (d / "bad.png").string() + " --out " +
                       (d / "x.mimik").string());
    INFO(r4.out);
    CHECK(r4.code == 3);
    CHECK(contains(r4.out, "bad.png"));
    CHECK(contains(r4.out, "pixel (1, 1)"));
    CHECK(!contains(r4.out, "phantom ..."));  // before the first stage
    CHECK(!fs::exists(d / "x.mimik"));
    fs::remove_all(d);
}

TEST_CASE("cli.checks_first: values, data files and output folders are checked before any work") {
    const fs::path d = temp_dir("first");
    const std::string out = " --out " + (d / "o.mimik").string();
    // Not one stage starts: the progress lines ("phantom ...") never appear.
    auto no_work = [](const Run& r) { return !contains(r.out, "phantom ...") && !contains(r.out, "read CT ..."); };
    Run r = run("bake --phantom --block-size 60" + out);
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "block_size: must be a multiple of 8 (got 60)"));
    CHECK(no_work(r));
    r = run("bake --phantom --stiffness-db db.json" + out);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "stiffness_db"));
    // An emotions file whose recipe names an action unit the FACS table lacks: exit 3 at once.
    const std::string emotions = (d / "emotions.json").string();
    std::ofstream(emotions) << R"({"format": "mimik-emotions", "version": 1, "emotions": [
        {"name": "happiness", "recipe": "6+12+99"}]})";
    r = run("bake --phantom --emotions " + emotions + out);
    CHECK(r.code == 3);
    CHECK(contains(r.out, emotions + ": emotions[0].recipe"));
    CHECK(no_work(r));
    r = run("bake --phantom --muscles " + (d / "absent_muscles.json").string() + out);
    CHECK(r.code == 3);
    CHECK(contains(r.out, "absent_muscles.json"));
    CHECK(no_work(r));
    // An output folder that cannot be made (a file is in the way): exit 5 at once.
    std::ofstream((d / "a_file").string()) << "x";
    r = run("bake --phantom --out " + (d / "a_file" / "o.mimik").string());
    CHECK(r.code == 5);
    CHECK(contains(r.out, "a_file"));
    CHECK(no_work(r));
    r = run("bake --phantom --previews " + (d / "a_file" / "p").string() + out);
    CHECK(r.code == 5);
    CHECK(no_work(r));
    CHECK(!fs::exists(d / "o.mimik"));
    fs::remove_all(d);
}

TEST_CASE("cli.config_values: numbers out of range and relative paths in a config file") {
    const fs::path d = temp_dir("config_values");
    fs::create_directories(d / "sub");
    const std::string huge = (d / "huge.json").string();
    std::ofstream(huge) << R"({"phantom": true, "nodes": 1e999})";
    Run r = run("bake --config " + huge);
    INFO(r.out);
    CHECK(r.code == 3);
    CHECK(contains(r.out, huge + ": nodes: number out of range"));
    CHECK(contains(r.out, "1e999"));
    const std::string big = (d / "big.json").string();
    std::ofstream(big) << R"({"phantom": true, "nodes": 99999999999})";
    r = run("bake --config " + big);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "nodes: must be in 0 .. 200000 (got 99999999999)"));
    // "scan" in a config is relative to the config's folder, not the working folder.
    const std::string rel = (d / "sub" / "rel.json").string();
    std::ofstream(rel) << R"({"scan": "face.obj", "out": "face.mimik"})";
    r = run("bake --config " + rel);
    CHECK(r.code == 3);
    CHECK(contains(r.out, (d / "sub" / "face.obj").string() + ": --scan: no such file"));
    fs::remove_all(d);
}

TEST_CASE("cli.input_errors: a missing or corrupt input exits 3 naming the file") {
    const fs::path d = temp_dir("input");
    Run r = run("inspect " + (d / "nothing.mimik").string());
    CHECK(r.code == 3);
    CHECK(contains(r.out, "nothing.mimik"));
    r = run("render " + (d / "nothing.mimik").string());
    CHECK(r.code == 3);
    CHECK(contains(r.out, "nothing.mimik"));
    r = run("export " + (d / "nothing.mimik").string());
    CHECK(r.code == 3);
    r = run("bake --ct " + (d / "no_ct.nrrd").string() + " --out " + (d / "o.mimik").string());
    CHECK(r.code == 3);
    CHECK(contains(r.out, "no_ct.nrrd"));
    std::ofstream((d / "junk.mimik").string()) << "this is not a mimik file";
    r = run("inspect " + (d / "junk.mimik").string());
    CHECK(r.code == 3);
    CHECK(contains(r.out, "junk.mimik"));
    fs::remove_all(d);
}

TEST_CASE("cli.inspect: counts, encodings, blocks and checksum of a known file") {
    const fs::path d = temp_dir("inspect");
    const std::string file = known_file(d);
    Run r = run("inspect " + file);
    INFO(r.out);
    CHECK(r.code == 0);
    CHECK(contains(r.out, "checksum verified"));
    CHECK(contains(r.out, "nodes          320"));
    CHECK(contains(r.out, "triangles      570"));  // 2 * 19 * 15
    CHECK(contains(r.out, "texcoords      yes"));
    for (const char* e : {"surprise", "fear", "disgust", "anger", "happiness", "sadness"}) CHECK(contains(r.out, e));
    CHECK(contains(r.out, "int16"));
    CHECK(contains(r.out, "/ 5 "));  // 320 nodes in blocks of 64

    r = run("inspect --json " + file);
    CHECK(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["nodes"] == 320);
    CHECK(j["fields"].size() == 6);
    CHECK(j["fields"][0]["block_count"] == 5);
    CHECK(j["fields"][0]["encoding"] == "int16");
    CHECK(j["checksum"] == "ok");
    CHECK(j["render_lods"].empty());
    CHECK(!contains(r.out, "render copy"));

    // A file with two decimated copies for rendering (--render-lod): each copy's
    // triangle count, in the text and the JSON.
    {
        mimik::MimikAsset a = mimik::test_face(20, 16);
        using Tris = std::decay_t<decltype(a.render_lods)>::value_type;
        for (const Eigen::Index count : {Eigen::Index(101), Eigen::Index(37)}) {
            Tris t(count, 3);
            for (Eigen::Index i = 0; i < count; ++i)
                for (int c = 0; c < 3; ++c) t(i, c) = a.F(i, c);
            a.render_lods.push_back(t);
        }
        const std::string lod = (d / "lod.mimik").string();
        mimik::write_mimik(lod, a);
        Run l = run("inspect " + lod);
        INFO(l.out);
        CHECK(l.code == 0);
        CHECK(contains(l.out, "render copy    101 triangles (decimated, for rendering)"));
        CHECK(contains(l.out, "render copy    37 triangles (decimated, for rendering)"));
        l = run("inspect --json " + lod);
        CHECK(l.code == 0);
        CHECK(nlohmann::json::parse(l.out)["render_lods"] == nlohmann::json::array({101, 37}));
    }

    // One flipped byte in the middle: the checksum no longer verifies.
    std::vector<uint8_t> bytes = mimik::read_file(file);
    bytes[bytes.size() / 2] ^= 0x5a;
    const std::string bad = (d / "flipped.mimik").string();
    mimik::write_file_atomic(bad, bytes);
    r = run("inspect " + bad);
    CHECK(r.code == 3);
    CHECK((contains(r.out, "MISMATCH") || contains(r.out, "not a valid")));
    fs::remove_all(d);
}

TEST_CASE("cli.render: a PNG whose pixels follow the weights") {
    const fs::path d = temp_dir("render");
    const std::string file = known_file(d);
    const std::string neutral = (d / "neutral.png").string(), mix = (d / "mix.png").string(),
                      again = (d / "again.png").string(), side = (d / "side.png").string();
    CHECK(run("render " + file + " --out " + neutral + " --size 160x120").code == 0);
    CHECK(run("render " + file + " --weights happiness=0.7,surprise=0.3 --out " + mix + " --size 160x120").code == 0);
    CHECK(run("render " + file + " --weights surprise=0.3,happiness=0.7 --out " + again + " --size 160x120").code == 0);
    CHECK(run("render " + file + " --yaw 40 --out " + side + " --size 160x120").code == 0);
    const mimik::Image a = mimik::read_image(neutral, 3), b = mimik::read_image(mix, 3),
                       c = mimik::read_image(again, 3), s = mimik::read_image(side, 3);
    REQUIRE(a.width == 160);
    REQUIRE(a.height == 120);
    int differ = 0, centre_bg = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 3)
        if (std::abs(int(a.pixels[i]) - int(b.pixels[i])) + std::abs(int(a.pixels[i + 1]) - int(b.pixels[i + 1])) > 6)
            ++differ;
    CHECK(differ > 100);                 // the mix changes the face
    CHECK(b.pixels == c.pixels);         // order of the weights does not matter
    CHECK(a.pixels != s.pixels);         // the yaw turns the view
    const uint8_t* corner = a.at(0, 0);
    const uint8_t* centre = a.at(80, 60);
    centre_bg = std::abs(int(corner[0]) - int(centre[0])) + std::abs(int(corner[2]) - int(centre[2]));
    CHECK(centre_bg > 30);               // the face covers the centre, the corner is background
    // Missing folders are created; the picture is the same.
    const std::string deep = (d / "new" / "folder" / "mix.png").string();
    CHECK(run("render " + file + " --weights happiness=0.7,surprise=0.3 --out " + deep + " --size 160x120").code == 0);
    CHECK(mimik::read_image(deep, 3).pixels == b.pixels);
    fs::remove_all(d);
}

TEST_CASE("cli.export: glb from a .mimik keeps the emotion names") {
    const fs::path d = temp_dir("export");
    const std::string file = known_file(d);
    const std::string glb = (d / "face.glb").string();
    const Run r = run("export " + file + " --out " + glb + " --animate");
    INFO(r.out);
    CHECK(r.code == 0);
    const std::vector<uint8_t> bytes = mimik::read_file(glb);
    REQUIRE(bytes.size() > 20);
    const std::string json(bytes.begin() + 20, bytes.begin() + 20 + (bytes[12] | bytes[13] << 8 | bytes[14] << 16));
    CHECK(contains(json, "\"targetNames\":[\"surprise\",\"fear\",\"disgust\",\"anger\",\"happiness\",\"sadness\"]"));
    CHECK(contains(json, "\"animations\""));
    CHECK(run("export " + file + " --out " + (d / "face.obj").string()).code == 2);
    CHECK(run("export " + file + " --out " + (d / "a" / "b" / "face.gltf").string()).code == 0);
    CHECK(fs::exists(d / "a" / "b" / "face.gltf"));
    fs::remove_all(d);
}

TEST_CASE("cli.demo: a small demo writes every file") {
    const fs::path d = temp_dir("demo");
    const Run r = run("demo --out " + d.string() + " --nodes 1500 --voxel-mm 2 --slice-mm 2.5 --size 128x128");
    INFO(r.out);
    REQUIRE(r.code == 0);
    const std::vector<std::string> files = {"demo.mimik", "demo.glb", "neutral.png", "surprise.png", "fear.png",
                                            "disgust.png", "anger.png", "happiness.png", "sadness.png",
                                            "mix_happiness70_surprise30.png", "neutral_side.png", "neutral_back.png",
                                            "contact_sheet.png"};
    for (const std::string& f : files) {
        CHECK_MESSAGE(fs::exists(d / f), f);
        CHECK(contains(r.out, f));
    }
    CHECK(contains(r.out, "Summary"));
    CHECK(contains(r.out, "peak memory"));
    CHECK(temporaries(d).empty());
    const mimik::Image sheet = mimik::read_image((d / "contact_sheet.png").string(), 3);
    CHECK(sheet.width == 4 * 128);
    CHECK(sheet.height > 2 * 128);
    // Keep the folder for the glTF validator test (cli.demo_gltf_validator).
    fs::create_directories(MIMIK_CLI_TEST_OUT);
    fs::copy_file(d / "demo.glb", fs::path(MIMIK_CLI_TEST_OUT) / "demo.glb", fs::copy_options::overwrite_existing);
    fs::remove_all(d);
}

TEST_CASE("cli.interrupt: SIGINT removes the temporary of a write in flight") {
    // Deterministic: the child's temporary is a FIFO, so its atomic write blocks
    // in open() until the parent interrupts it.
    const fs::path d = temp_dir("fifo");
    const std::string target = (d / "out.mimik").string();
    int ready[2];
    REQUIRE(pipe(ready) == 0);
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        close(ready[0]);
        mimik::install_interrupt_cleanup();
        const std::string tmp = target + ".tmp-" + std::to_string(long(getpid()));
        if (mkfifo(tmp.c_str(), 0600) != 0) _exit(90);
        if (write(ready[1], "r", 1) != 1) _exit(91);
        const std::vector<uint8_t> bytes(1 << 20, 7);
        try {
            mimik::write_file_atomic(target, bytes);
        } catch (...) {
            _exit(93);
        }
        _exit(0);
    }
    close(ready[1]);
    char c;
    REQUIRE(read(ready[0], &c, 1) == 1);
    close(ready[0]);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const std::string tmp = target + ".tmp-" + std::to_string(long(child));
    CHECK(fs::exists(tmp));  // the write is in flight
    kill(child, SIGINT);
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + SIGINT);
    CHECK(!fs::exists(tmp));
    CHECK(!fs::exists(target));
    fs::remove_all(d);
}

TEST_CASE("cli.interrupt_bake: an interrupted demo leaves no partial file") {
    const fs::path d = temp_dir("interrupt");
    int interrupted = 0;
    for (int delay_ms : {200, 1000, 3000, 6000}) {
        const fs::path out = d / std::to_string(delay_ms);
        const pid_t child = fork();
        REQUIRE(child >= 0);
        if (child == 0) {
            const int devnull = open("/dev/null", O_WRONLY);
            dup2(devnull, 1);
            dup2(devnull, 2);
            execl(kBake.c_str(), kBake.c_str(), "demo", "--out", out.c_str(), "--nodes", "1500", "--voxel-mm",
                  "2.5", "--slice-mm", "3", "--size", "256x256", static_cast<char*>(nullptr));
            _exit(127);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        kill(child, SIGINT);
        int status = 0;
        REQUIRE(waitpid(child, &status, 0) == child);
        // On a loaded machine the 200 ms signal can come while the program is
        // still being loaded, before it installs its handler: it then dies of
        // SIGINT having written nothing.
        if (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) {
            CHECK(!fs::exists(out / "demo.mimik"));
            continue;
        }
        REQUIRE(WIFEXITED(status));
        const int code = WEXITSTATUS(status);
        INFO("delay " << delay_ms << " ms, exit " << code);
        CHECK((code == 0 || code == 128 + SIGINT));
        if (code == 128 + SIGINT) ++interrupted;
        if (fs::exists(out)) {
            CHECK(temporaries(out).empty());
            // Whatever was written is complete: the .mimik loads and verifies.
            if (fs::exists(out / "demo.mimik")) {
                mimik_avatar* a = nullptr;
                CHECK(mimik_load_file((out / "demo.mimik").c_str(), nullptr, &a) == MIMIK_SUCCESS);
                mimik_free(a);
            }
            for (const auto& e : fs::directory_iterator(out))
                if (e.path().extension() == ".png") CHECK(mimik::read_image(e.path().string()).width > 0);
        }
    }
    CHECK(interrupted > 0);
    fs::remove_all(d);
}

TEST_CASE("cli.docs: docs/cli.md lists every bake setting with its current default") {
    std::ifstream in(MIMIK_CLI_DOCS);
    REQUIRE(in.good());
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(contains(doc, mimik::bake_settings_markdown()));
    for (const char* cmd : {"mimik-bake demo", "mimik-bake phantom", "mimik-bake bake", "mimik-bake inspect",
                            "mimik-bake render", "mimik-bake export"})
        CHECK(contains(doc, std::string("## `") + cmd + "`"));
}

TEST_CASE("cli.progress: on a terminal the clock is redrawn during a stage that reports no steps") {
    FILE* f = std::tmpfile();
    REQUIRE(f != nullptr);
    {
        mimik::ConsoleProgress p(mimik::Verbosity::Normal, f, 1);
        p.begin("factorise", 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(3500));
        p.end("done");
    }
    std::rewind(f);
    std::string text;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
    // The line at begin, then at least two redraws (once a second).
    size_t draws = 0;
    for (size_t at = text.find("factorise"); at != std::string::npos; at = text.find("factorise", at + 1)) ++draws;
    INFO(text);
    CHECK(draws >= 1 + 2 + 1);  // begin, at least two ticks, the end line
}
