// mimik-bake batch end to end (item 4 of issue 15), on coarse phantoms so that
// the suite stays quick: the same input bakes the same bytes on one thread or
// two; a six-row manifest (phantom variants, james, a broken file) baked as one
// shard and as three concurrent shards sharing one results file gives the same
// outputs and result lines; a run killed twice (SIGTERM, then SIGKILL) resumes
// and bakes nothing that had finished; the broken row reports its error and
// the others succeed.
#include <doctest/doctest.h>

#include "batch_test_util.hpp"
#include "cli/bake_config.hpp"
#include "cli/batch_manifest.hpp"

#include <mimik.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <map>
#include <set>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kBake = MIMIK_BAKE_EXE;
const fs::path kOut = MIMIK_BATCH_TEST_OUT;
const fs::path kShared = MIMIK_SHARED_DATA_DIR;

struct Env {
    std::vector<std::pair<std::string, std::string>> vars;
};

// Starts mimik-bake (or argv[0] when it is a path) in cwd with extra
// environment variables; its output goes to log.
pid_t start(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& log, const Env& env = {}) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        for (const auto& kv : env.vars) setenv(kv.first.c_str(), kv.second.c_str(), 1);
        // args[0] a path ("/bin/sh"): that program; else mimik-bake with args.
        const bool program = !args.empty() && args[0][0] == '/';
        std::vector<char*> argv;
        if (!program) argv.push_back(const_cast<char*>(kBake.c_str()));
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

int finish(pid_t pid) {
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Run {
    int code = -1;
    std::string out;
};

Run run(const std::vector<std::string>& args, const fs::path& cwd, const Env& env = {}) {
    const fs::path log = fs::temp_directory_path() / ("mimik-batch-run-" + std::to_string(getpid()) + ".log");
    fs::remove(log);
    Run r;
    r.code = finish(start(args, cwd, log, env));
    r.out = read_text(log);
    fs::remove(log);
    return r;
}

std::vector<json> result_lines(const fs::path& p) {
    std::vector<json> lines;
    std::ifstream in(p);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) lines.push_back(json::parse(line));
    return lines;
}

// The fields of a result line that depend only on the row and the bake.
json outcome(const json& j) {
    json o;
    for (const char* k : {"row", "line", "input", "output", "status", "exit_code", "input_hash", "output_hash",
                          "glb_hash", "error"})
        if (j.contains(k)) o[k] = j[k];
    return o;
}

std::vector<std::string> temporaries(const fs::path& dir) {
    std::vector<std::string> t;
    if (!fs::exists(dir)) return t;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (contains(e.path().filename().string(), ".tmp-")) t.push_back(e.path().string());
    return t;
}

bool have_james() { return fs::exists(kShared / "scans/james/james.obj"); }

// The six rows: four phantom variants (CT resolution, node count, jaw,
// encoding, glTF), james from the shared scans (a fifth phantom variant where
// they are absent), and a broken OBJ. Options as objects in JSON lines and as
// flag strings in CSV.
struct Row {
    std::string input, landmarks, output;
    std::vector<std::string> flags;
};

std::vector<Row> six_rows(const fs::path& dir) {
    write_text(dir / "broken.obj", "v 0 0 0\nv 1 0 0\nv 1 1\nf 1 2 3\n");
    std::vector<Row> rows = {
        {"phantom", "", "out/p0.mimik", {"--phantom-voxel-mm", "4", "--phantom-slice-mm", "4", "--nodes", "500"}},
        {"phantom", "", "out/p1.mimik",
         {"--phantom-voxel-mm", "4", "--phantom-slice-mm", "4", "--nodes", "700", "--glb", "out/p1.glb"}},
        {"phantom", "", "out/p2.mimik",
         {"--phantom-voxel-mm", "3.5", "--phantom-slice-mm", "4", "--nodes", "500", "--jaw", "--encoding", "float16"}},
        {"phantom", "", "out/p3.mimik", {"--phantom-voxel-mm", "4", "--phantom-slice-mm", "3.5", "--nodes", "600"}},
        {"broken.obj", "", "out/broken.mimik", {"--nodes", "500"}},
        {"phantom", "", "out/p5.mimik", {"--phantom-voxel-mm", "4", "--phantom-slice-mm", "4", "--nodes", "400"}},
    };
    if (have_james())
        rows[3] = {(kShared / "scans/james/james.obj").string(), (kShared / "scans/james/james.ljson").string(),
                   "out/james.mimik", {"--nodes", "600", "--glb", "out/james.glb"}};
    else
        MESSAGE("no shared scans at " << kShared << ": row 3 is a fifth phantom variant instead of james");
    return rows;
}

void write_jsonl(const fs::path& path, const std::vector<Row>& rows) {
    std::string text;
    for (const Row& r : rows) {
        json o = json::object();
        for (size_t i = 0; i < r.flags.size(); ++i) {
            std::string key = r.flags[i].substr(2);
            for (char& c : key)
                if (c == '-') c = '_';
            if (i + 1 < r.flags.size() && r.flags[i + 1].rfind("--", 0) != 0) {
                const std::string v = r.flags[++i];
                const bool number = v.find_first_not_of("0123456789.") == std::string::npos;
                o[key] = number ? json::parse(v) : json(v);
            } else {
                o[key] = true;
            }
        }
        json j = {{"input", r.input}, {"output", r.output}, {"options", o}};
        if (!r.landmarks.empty()) j["landmarks"] = r.landmarks;
        text += j.dump() + "\n";
    }
    write_text(path, text);
}

void write_csv(const fs::path& path, const std::vector<Row>& rows) {
    std::string text = "input,landmarks,options,output\n";
    for (const Row& r : rows) {
        std::string flags;
        for (const std::string& f : r.flags) flags += (flags.empty() ? "" : " ") + f;
        text += r.input + "," + r.landmarks + ",\"" + flags + "\"," + r.output + "\n";
    }
    write_text(path, text);
}

std::map<std::string, std::string> output_bytes(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(dir / "out"))
        files[e.path().filename().string()] = read_text(e.path());
    return files;
}

// Searches a JSON document for a key that holds a time.
bool has_timing(const json& j) {
    if (j.is_object())
        for (auto it = j.begin(); it != j.end(); ++it)
            if (contains(it.key(), "second") || contains(it.key(), "time") || has_timing(it.value())) return true;
    if (j.is_array())
        for (const json& e : j)
            if (has_timing(e)) return true;
    return false;
}

json mimik_metadata_of(const fs::path& p) {
    mimik_avatar* a = nullptr;
    REQUIRE(mimik_load_file(p.c_str(), nullptr, &a) == MIMIK_SUCCESS);
    size_t size = 0;
    const char* text = mimik_metadata(a, &size);
    json j = text ? json::parse(text, text + size) : json();
    mimik_free(a);
    return j;
}

json glb_json(const fs::path& p) {
    const std::string bytes = read_text(p);
    REQUIRE(bytes.size() > 20);
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    return json::parse(bytes.substr(20, len));
}

// Waits until the results file holds at least n lines with this status.
void wait_for_status(const fs::path& results, const std::string& status, size_t n, pid_t pid) {
    for (int i = 0; i < 6000; ++i) {
        size_t count = 0;
        if (fs::exists(results)) {
            std::ifstream in(results);
            std::string line;
            while (std::getline(in, line)) count += contains(line, "\"status\":\"" + status + "\"");
        }
        if (count >= n) return;
        int st = 0;
        REQUIRE(waitpid(pid, &st, WNOHANG) == 0);  // the batch must still be running
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    FAIL("no result line with status " << status << " in " << results);
}

}  // namespace

TEST_CASE("batch.same_bytes: .mimik and .glb depend only on the inputs, on one thread or two") {
    const fs::path d = temp_dir("same-bytes");
    std::map<int, std::pair<std::string, std::string>> bytes;
    for (int threads : {1, 2}) {
        const std::string t = std::to_string(threads);
        const Run r = run({"bake", "--phantom", "--phantom-voxel-mm", "2", "--phantom-slice-mm", "2.5", "--nodes",
                           "1500", "--threads", t, "--out", "t" + t + "/head.mimik", "--glb", "t" + t + "/x/head.glb",
                           "--report", "t" + t + "/report.json", "-q"},
                          d);
        INFO(r.out);
        REQUIRE(r.code == 0);
        bytes[threads] = {read_text(d / ("t" + t) / "head.mimik"), read_text(d / ("t" + t) / "x/head.glb")};
    }
    CHECK(bytes[1].first == bytes[2].first);
    CHECK(bytes[1].second == bytes[2].second);

    // No timings in the asset; where it came from is.
    const json meta = mimik_metadata_of(d / "t1/head.mimik");
    CHECK_FALSE(has_timing(meta));
    const std::string hash = meta["provenance"]["input_hash"];
    CHECK(hash.rfind("sha256:", 0) == 0);
    CHECK(meta["provenance"]["settings"]["nodes"] == 1500);
    CHECK_FALSE(meta["provenance"]["settings"].contains("threads"));
    CHECK(glb_json(d / "t1/x/head.glb")["asset"]["extras"]["mimik_input_hash"] == hash);
    // The timings are in the report instead, with the hashes of the outputs.
    const json report = json::parse(read_text(d / "t2/report.json"));
    CHECK(report["input_hash"] == hash);
    CHECK(report["threads"] == 2);
    CHECK(report["seconds"].get<double>() > 0);
    CHECK(report["peak_memory_mib"].get<double>() > 10);
    bool factorise = false;
    for (const json& s : report["stages"]) factorise = factorise || s["stage"] == "factorise";
    CHECK(factorise);
    REQUIRE(report["outputs"].size() == 2);
    CHECK(report["outputs"][0]["bytes"] == bytes[2].first.size());
    fs::remove_all(d);
}

TEST_CASE("batch.cli: errors of the batch itself, --dry-run") {
    const fs::path d = temp_dir("cli");
    Run r = run({"batch", "absent.jsonl"}, d);
    CHECK(r.code == 3);
    CHECK(contains(r.out, "absent.jsonl"));
    write_text(d / "m.jsonl", "{\"input\": \"phantom\", \"output\": \"out/a.mimik\"}\n");
    r = run({"batch", "m.jsonl", "--shard", "3/3"}, d);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "--shard"));
    r = run({"batch", "m.jsonl"}, d, {{{"JOB_COMPLETION_INDEX", "1"}}});
    CHECK(r.code == 2);
    CHECK(contains(r.out, "--shard-count"));
    r = run({"batch", "m.jsonl", "--shard-count", "2"}, d, {{{"JOB_COMPLETION_INDEX", "3"}}});
    CHECK(r.code == 2);
    CHECK(contains(r.out, "JOB_COMPLETION_INDEX"));
    r = run({"batch", "m.jsonl", "--dry-run"}, d, {{{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "1"}}});
    CHECK(r.code == 0);
    CHECK(contains(r.out, "would bake out/a.mimik"));
    CHECK(contains(r.out, "SLURM_ARRAY_TASK_ID=0"));
    CHECK_FALSE(fs::exists(d / "m.results.jsonl"));
    CHECK_FALSE(fs::exists(d / "out"));
    // {shard} in --results: one results file per shard; a row the manifest got wrong fails alone (exit 2).
    write_text(d / "bad.jsonl", "{\"input\": \"phantom\", \"output\": \"out/a.mimik\", \"options\": \"--nodes x\"}\n"
                                "{\"input\": \"phantom\", \"output\": \"out/b.mimik\", \"options\": {\"nodes\": \"9\"}}\n");
    r = run({"batch", "bad.jsonl", "--shard", "1/2", "--results", "r/results-{shard}.jsonl"}, d);
    CHECK(r.code == 1);
    const std::vector<json> bad = result_lines(d / "r/results-1.jsonl");
    REQUIRE(bad.size() == 1);
    CHECK(bad[0]["row"] == 1);
    CHECK(bad[0]["exit_code"] == 2);
    CHECK(contains(bad[0]["error"], "bad.jsonl: line 2: options: nodes: must be an integer (got \"9\")"));
    CHECK(contains(r.out, "row 1 (line 2): failed"));

    // A row that takes too long is stopped, reported, and does not stop the batch.
    write_text(d / "slow.jsonl", "{\"input\": \"phantom\", \"output\": \"out/slow.mimik\"}\n"
                                 "{\"input\": \"nothing.obj\", \"output\": \"out/n.mimik\"}\n");
    r = run({"batch", "slow.jsonl", "--timeout", "0.5", "-q"}, d);
    CHECK(r.code == 1);
    const std::vector<json> slow = result_lines(d / "slow.results.jsonl");
    REQUIRE(slow.size() == 2);
    CHECK(slow[0]["status"] == "failed");
    CHECK(slow[0]["exit_code"] == 128 + SIGTERM);
    CHECK(contains(slow[0]["error"], "timed out after"));
    CHECK(slow[1]["status"] == "failed");  // a missing input: named, exit 3, no child
    CHECK(slow[1]["exit_code"] == 3);
    CHECK(contains(slow[1]["error"], "nothing.obj"));
    CHECK(temporaries(d).empty());
    r = run({"batch", "--help"}, d);
    CHECK(r.code == 0);
    for (const char* flag : {"--shard", "--shard-count", "--results", "--threads", "--timeout", "--retry-failed",
                             "--force", "--dry-run"})
        CHECK(contains(r.out, flag));
    fs::remove_all(d);
}

TEST_CASE("batch.six_rows: three shards bake what one shard bakes; the broken row fails alone") {
    const fs::path one = kOut / "one", three = kOut / "three";
    fs::remove_all(one);
    fs::remove_all(three);
    const std::vector<Row> rows = six_rows(one);
    six_rows(three);
    write_jsonl(one / "heads.jsonl", rows);
    write_jsonl(three / "heads.jsonl", rows);

    const Run r = run({"batch", "heads.jsonl", "--threads", "1", "-q"}, one);
    INFO(r.out);
    CHECK(r.code == 1);  // one row failed
    CHECK(contains(r.out, "6 rows: 5 ok, 0 skipped, 1 failed"));
    CHECK(contains(r.out, "heads per hour"));
    CHECK(contains(r.out, "peak memory"));

    // Three shards at once (two threads each), appending to one results file.
    std::vector<pid_t> shards;
    for (int i = 0; i < 3; ++i)
        shards.push_back(start({"batch", "heads.jsonl", "--shard", std::to_string(i) + "/3", "--threads", "2", "-q"},
                               three, three / ("shard" + std::to_string(i) + ".log")));
    for (int i = 0; i < 3; ++i) {
        const int code = finish(shards[size_t(i)]);
        INFO("shard " << i << ": " << read_text(three / ("shard" + std::to_string(i) + ".log")));
        CHECK(code == (i == 4 % 3 ? 1 : 0));  // row 4 (the broken one) is in shard 1
    }

    const std::vector<json> a = result_lines(one / "heads.results.jsonl");
    std::vector<json> b = result_lines(three / "heads.results.jsonl");
    REQUIRE(a.size() == 6);
    REQUIRE(b.size() == 6);
    std::sort(b.begin(), b.end(), [](const json& x, const json& y) { return x["row"] < y["row"]; });
    for (size_t i = 0; i < 6; ++i) {
        CHECK(a[i]["row"] == long(i));
        CHECK(outcome(a[i]) == outcome(b[i]));
        CHECK(a[i]["shard"] == "0/1");
        CHECK(b[i]["shard"] == std::to_string(i % 3) + "/3");
        for (const char* k : {"seconds", "started", "finished", "host", "baker"}) CHECK(a[i].contains(k));
        if (i == 4) {
            CHECK(a[i]["status"] == "failed");
            CHECK(a[i]["exit_code"] == 3);
            CHECK(contains(a[i]["error"], "broken.obj"));
            CHECK(contains(a[i]["error"], "line 3"));
            CHECK(contains(a[i]["command"], "mimik-bake"));
        } else {
            CHECK(a[i]["status"] == "ok");
            CHECK(a[i]["exit_code"] == 0);
            CHECK(a[i]["peak_memory_mib"].get<double>() > 10);
            CHECK(a[i]["output_hash"].get<std::string>().rfind("sha256:", 0) == 0);
        }
    }
    CHECK(output_bytes(one) == output_bytes(three));
    CHECK(temporaries(one).empty());
    CHECK(temporaries(three).empty());
    // A second run skips every finished row and does not retry the broken one.
    const Run again = run({"batch", "heads.jsonl", "-q"}, one);
    CHECK(again.code == 1);
    CHECK(contains(again.out, "6 rows: 0 ok, 5 skipped, 1 failed"));
    const std::vector<json> c = result_lines(one / "heads.results.jsonl");
    REQUIRE(c.size() == 12);
    CHECK(c[10]["status"] == "failed");
    CHECK(c[10]["error"] == a[4]["error"]);
    const Run retry = run({"batch", "heads.jsonl", "--retry-failed", "--shard", "1/3", "-q"}, one);
    CHECK(contains(retry.out, "2 rows: 0 ok, 1 skipped, 1 failed"));
    CHECK(contains(result_lines(one / "heads.results.jsonl").back()["command"], "broken.obj"));

    // The skip is by the stored input hash, not by the files being there: in
    // the three-shard folder (one/ stays the reference of batch.resume), a row
    // whose options changed, a row whose glTF is gone and a broken file that
    // changed are baked again; the unchanged rows are skipped.
    std::vector<Row> changed = rows;
    REQUIRE(changed[0].flags[4] == "--nodes");
    changed[0].flags[5] = "450";
    write_jsonl(three / "heads.jsonl", changed);
    fs::remove(three / "out/p1.glb");
    write_text(three / "broken.obj", "v 0 0 0\nv 1 x 0\nf 1 2 3\n");
    const Run rerun = run({"batch", "heads.jsonl", "--threads", "1", "-q"}, three);
    INFO(rerun.out);
    CHECK(rerun.code == 1);
    CHECK(contains(rerun.out, "6 rows: 2 ok, 3 skipped, 1 failed"));
    const std::vector<json> d = result_lines(three / "heads.results.jsonl");
    REQUIRE(d.size() == 12);
    std::vector<json> latest(d.begin() + 6, d.end());
    std::sort(latest.begin(), latest.end(), [](const json& x, const json& y) { return x["row"] < y["row"]; });
    for (size_t i = 0; i < 6; ++i) {
        INFO("row " << i << ": " << latest[i].dump());
        CHECK(latest[i]["row"] == long(i));
        if (i == 0) {  // other options: another input hash, other bytes
            CHECK(latest[i]["status"] == "ok");
            CHECK(latest[i]["input_hash"] != b[i]["input_hash"]);
            CHECK(latest[i]["output_hash"] != b[i]["output_hash"]);
        } else if (i == 1) {  // the same input baked again: the same bytes
            CHECK(latest[i]["status"] == "ok");
            CHECK(latest[i]["input_hash"] == b[i]["input_hash"]);
            CHECK(latest[i]["output_hash"] == b[i]["output_hash"]);
            CHECK(latest[i]["glb_hash"] == b[i]["glb_hash"]);
        } else if (i == 4) {  // another broken file: baked, not the remembered failure
            CHECK(latest[i]["status"] == "failed");
            CHECK(latest[i]["input_hash"] != b[i]["input_hash"]);
            CHECK(contains(latest[i]["error"], "broken.obj: line 2"));
            CHECK(contains(latest[i]["command"], "broken.obj"));
        } else {
            CHECK(latest[i]["status"] == "skipped");
            CHECK(latest[i]["output_hash"] == b[i]["output_hash"]);
        }
    }
    CHECK(read_text(three / "out/p1.glb") == read_text(one / "out/p1.glb"));
    CHECK(temporaries(three).empty());
}

TEST_CASE("batch.resume: a run killed twice resumes and bakes nothing that had finished") {
    const fs::path d = kOut / "resume", reference = kOut / "one";
    fs::remove_all(d);
    const std::vector<Row> rows = six_rows(d);
    write_csv(d / "heads.csv", rows);  // the same rows as CSV
    const fs::path results = d / "heads.results.jsonl";

    // 1. SIGTERM (scancel, a pod deletion) once a row has finished.
    pid_t pid = start({"batch", "heads.csv", "--threads", "1"}, d, d / "run1.log");
    wait_for_status(results, "ok", 1, pid);
    kill(pid, SIGTERM);
    CHECK(finish(pid) == 128 + SIGTERM);
    CHECK(temporaries(d).empty());
    size_t lines1 = result_lines(results).size();
    // 2. SIGKILL (a node lost, the OOM killer) once another row has finished.
    pid = start({"batch", "heads.csv", "--threads", "1"}, d, d / "run2.log");
    size_t ok_before = 0;
    for (const json& j : result_lines(results)) ok_before += j["status"] == "ok";
    wait_for_status(results, "ok", ok_before + 1, pid);
    kill(pid, SIGKILL);
    CHECK(finish(pid) == 128 + SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its row's process follows it (SIGTERM)

    // What had finished, and when it was written.
    std::map<long, fs::file_time_type> finished;
    for (const json& j : result_lines(results))
        if (j["status"] == "ok") finished[j["row"].get<long>()] = fs::last_write_time(d / j["output"].get<std::string>());
    REQUIRE(finished.size() >= 2);
    REQUIRE(finished.size() < 5);
    // A temporary of an unfinished row, as a SIGKILL at the wrong moment leaves it.
    long unfinished = -1;
    for (long i = 0; i < 6 && unfinished < 0; ++i)
        if (i != 4 && !finished.count(i)) unfinished = i;
    const fs::path stale = d / (rows[size_t(unfinished)].output + ".tmp-999999");
    write_text(stale, "partial");

    // 3. The resumed run finishes the rest.
    const Run r = run({"batch", "heads.csv", "--threads", "2"}, d);
    INFO(r.out);
    CHECK(r.code == 1);
    CHECK_FALSE(fs::exists(stale));
    std::vector<json> all = result_lines(results);
    CHECK(all.size() > lines1);
    std::map<long, int> baked;
    for (const json& j : all) baked[j["row"].get<long>()] += j["status"] == "ok";
    const std::vector<json> last(all.end() - 6, all.end());
    for (const json& j : last) {
        const long row = j["row"];
        INFO("row " << row << ": " << j.dump());
        if (row == 4) {
            CHECK(j["status"] == "failed");
            CHECK(contains(j["error"], "broken.obj"));
            continue;
        }
        CHECK(baked[row] <= 1);  // never baked twice
        if (finished.count(row)) {
            CHECK(j["status"] == "skipped");
            CHECK(fs::last_write_time(d / j["output"].get<std::string>()) == finished[row]);
        } else {
            CHECK(j["status"] == "ok");
        }
    }
    CHECK(temporaries(d).empty());
    if (fs::exists(reference / "out")) CHECK(output_bytes(d) == output_bytes(reference));
    else MESSAGE("batch.six_rows has not run: the outputs are not compared with an uninterrupted run");
}

namespace {

// The fenced block after "<!-- batch-test: NAME -->" in docs/batch.md.
std::string doc_block(const std::string& doc, const std::string& name) {
    const std::string marker = "<!-- batch-test: " + name + " -->";
    const size_t at = doc.find(marker);
    REQUIRE_MESSAGE(at != std::string::npos, "docs/batch.md has no " << marker);
    const size_t open = doc.find("```", at);
    const size_t body = doc.find('\n', open) + 1;
    const size_t close = doc.find("\n```", body);
    REQUIRE(close != std::string::npos);
    return doc.substr(body, close + 1 - body);
}

// The value after "key" on the line that holds it ("#SBATCH --array=0-99%20" -> "0-99%20").
std::string value_after(const std::string& text, const std::string& key) {
    const size_t at = text.find(key);
    REQUIRE_MESSAGE(at != std::string::npos, "no " << key);
    const size_t end = text.find_first_of(" \n#", at + key.size());
    return text.substr(at + key.size(), end - at - key.size());
}

// Two coarse phantom heads, and the folder the engine runs in.
fs::path engine_folder(const fs::path& d, const std::string& engine) {
    const fs::path dir = d / engine;
    write_text(dir / "heads.jsonl",
               "{\"input\": \"phantom\", \"output\": \"out/a.mimik\", \"options\": \"--phantom-voxel-mm 4 "
               "--phantom-slice-mm 4 --nodes 400\"}\n"
               "{\"input\": \"phantom\", \"output\": \"out/b.mimik\", \"options\": {\"phantom_voxel_mm\": 4, "
               "\"phantom_slice_mm\": 4, \"nodes\": 450, \"glb\": \"out/b.glb\"}}\n");
    return dir;
}

void check_engine(const fs::path& dir, const fs::path& results) {
    const std::vector<json> lines = result_lines(results);
    std::set<long> ok;
    for (const json& j : lines)
        if (j["status"] == "ok") ok.insert(j["row"].get<long>());
    CHECK(ok == std::set<long>{0, 1});
    CHECK(lines.size() == 2);
    CHECK(fs::exists(dir / "out/a.mimik"));
    CHECK(fs::exists(dir / "out/b.glb"));
}

}  // namespace

TEST_CASE("batch.docs: the manifests, the local line, the Slurm script and the Kubernetes Job of docs/batch.md run") {
    const std::string doc = read_text(MIMIK_BATCH_DOCS);
    const fs::path d = kOut / "docs";
    fs::remove_all(d);
    const Env path_env{{{"PATH", fs::path(kBake).parent_path().string() + ":" + std::getenv("PATH")}}};

    // The example manifests parse, and the CSV's rows are the JSON's first two.
    write_text(d / "manifest/heads.jsonl", doc_block(doc, "manifest-jsonl"));
    write_text(d / "manifest/heads.csv", doc_block(doc, "manifest-csv"));
    fs::create_directories(d / "manifest/ct/0002");
    const std::vector<mimik::ManifestRow> j = mimik::read_manifest((d / "manifest/heads.jsonl").string());
    const std::vector<mimik::ManifestRow> c = mimik::read_manifest((d / "manifest/heads.csv").string());
    REQUIRE(j.size() == 3);
    REQUIRE(c.size() == 2);
    for (const auto& r : j) CHECK_MESSAGE(r.error.empty(), r.error);
    for (size_t i = 0; i < 2; ++i) {
        CHECK_MESSAGE(c[i].error.empty(), c[i].error);
        CHECK(mimik::bake_config_args(c[i].config) == mimik::bake_config_args(j[i].config));
    }

    // One machine: the xargs line as it is.
    {
        const fs::path dir = engine_folder(d, "local");
        const std::string line = doc_block(doc, "local");
        const Run r = run({"/bin/sh", "-c", line}, dir, path_env);
        INFO(line << "\n" << r.out);
        CHECK(r.code == 0);
        check_engine(dir, dir / "heads.results.jsonl");
    }
    // One machine: the GNU parallel line as it is (scripts/install_deps.sh installs it).
    const bool have_parallel = run({"/bin/sh", "-c", "parallel --version | grep -q 'GNU parallel'"}, d).code == 0;
    if (have_parallel) {
        const fs::path dir = engine_folder(d, "parallel");
        const std::string line = doc_block(doc, "local-parallel");
        const Run r = run({"/bin/sh", "-c", line}, dir, path_env);
        INFO(line << "\n" << r.out);
        CHECK(r.code == 0);
        check_engine(dir, dir / "heads.results.jsonl");
        CHECK(output_bytes(dir) == output_bytes(d / "local"));
    } else {
        MESSAGE("GNU parallel is not installed (scripts/install_deps.sh installs it): its line in docs/batch.md is not run");
    }
    // Slurm: the script, once per array task, with the variables Slurm sets.
    {
        const fs::path dir = engine_folder(d, "slurm");
        const std::string script = doc_block(doc, "slurm");
        write_text(dir / "bake.sbatch", script);
        const std::string array = value_after(script, "#SBATCH --array=");
        const long lo = std::stol(array.substr(0, array.find('-')));
        const long hi = std::stol(array.substr(array.find('-') + 1));
        const std::string cpus = value_after(script, "#SBATCH --cpus-per-task=");
        // The tasks that own the two rows, and two that have none (the other
        // tasks of the array are like those two).
        std::vector<pid_t> running;
        for (long id : {lo, lo + 1, lo + 2, hi}) {
            Env env = path_env;
            env.vars.push_back({"SLURM_ARRAY_TASK_ID", std::to_string(id)});
            env.vars.push_back({"SLURM_ARRAY_TASK_COUNT", std::to_string(hi - lo + 1)});
            env.vars.push_back({"SLURM_ARRAY_TASK_MIN", std::to_string(lo)});
            env.vars.push_back({"SLURM_ARRAY_TASK_MAX", std::to_string(hi)});
            env.vars.push_back({"SLURM_CPUS_PER_TASK", cpus});
            running.push_back(start({"/bin/bash", "bake.sbatch"}, dir, dir / ("task" + std::to_string(id) + ".log"), env));
        }
        for (pid_t p : running) CHECK(finish(p) == 0);
        check_engine(dir, dir / value_after(script, "--results "));
    }
    // Kubernetes: the container's command in every pod of the Indexed Job.
    {
        const fs::path dir = engine_folder(d, "kubernetes");
        const std::string job = doc_block(doc, "kubernetes");
        const long completions = std::stol(value_after(job, "completions: "));
        CHECK(value_after(job, "completionMode: ") == "Indexed");
        const std::string command_line = job.substr(job.find("command: ") + 9, job.find('\n', job.find("command: ")) -
                                                                                   job.find("command: ") - 9);
        const json command = json::parse(command_line);
        std::vector<std::string> args = command.get<std::vector<std::string>>();
        REQUIRE(args.size() > 2);
        CHECK(args[0] == "mimik-bake");
        const auto count = std::find(args.begin(), args.end(), "--shard-count");
        REQUIRE(count != args.end());
        CHECK(*(count + 1) == std::to_string(completions));  // --shard-count agrees with completions
        args.erase(args.begin());
        std::vector<pid_t> running;
        for (long i : {0L, 1L, 2L, completions - 1})  // the pods with rows, and two without
            running.push_back(start(args, dir, dir / ("pod" + std::to_string(i) + ".log"),
                                    {{{"JOB_COMPLETION_INDEX", std::to_string(i)}}}));
        for (pid_t p : running) CHECK(finish(p) == 0);
        const auto results = std::find(args.begin(), args.end(), "--results");
        REQUIRE(results != args.end());
        check_engine(dir, dir / *(results + 1));
    }
    // The three engines baked the same bytes.
    CHECK(output_bytes(d / "local") == output_bytes(d / "slurm"));
    CHECK(output_bytes(d / "local") == output_bytes(d / "kubernetes"));
}
