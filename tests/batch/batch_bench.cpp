// mimik-batch-bench: heads per hour and peak memory per bake of
// `mimik-bake batch` on this machine, to size nodes.
//
// Writes a manifest of --rows phantom heads (the demo's CT resolution and
// --nodes skin nodes; --scan FILE --landmarks FILE adds as many rows of that
// scan), then bakes it twice with the unchanged command, into separate folders:
//   A  one shard, each bake with --threads 2 (the volume stages on both cores)
//   B  two shards side by side (what `xargs -P 2` runs), --threads 1 each
// and prints, from the batch's own result lines, heads per hour (rows / wall
// time from the first start to the last finish), the mean wall and CPU seconds
// per bake, heads per core-hour (3600 / CPU seconds: what a loaded or a larger
// machine scales by), the peak resident memory per bake (median and largest),
// and the ratio B / A.
//
//   mimik-batch-bench [--rows 4] [--nodes 8000] [--voxel-mm 1.2] [--slice-mm 1.5]
//                     [--scan FILE --landmarks FILE] [--keep DIR]

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kBake = MIMIK_BAKE_EXE;

pid_t start(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& log) {
    const pid_t pid = fork();
    if (pid < 0) {
        std::perror("fork");
        std::exit(1);
    }
    if (pid == 0) {
        if (chdir(cwd.c_str()) != 0) _exit(126);
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        std::vector<char*> argv = {const_cast<char*>(kBake.c_str())};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(kBake.c_str(), argv.data());
        _exit(127);
    }
    return pid;
}

// Seconds since the epoch of "2024-05-01T12:00:00.123Z".
double parse_time(const std::string& s) {
    std::tm t{};
    int ms = 0;
    std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour, &t.tm_min,
                &t.tm_sec, &ms);
    t.tm_year -= 1900;
    t.tm_mon -= 1;
    return double(timegm(&t)) + ms / 1000.0;
}

struct Figures {
    int ok = 0, failed = 0;
    double span = 0, heads_per_hour = 0, mean_seconds = 0, mean_cpu = 0, median_mib = 0, max_mib = 0;
};

Figures figures(const fs::path& results) {
    Figures f;
    std::ifstream in(results);
    std::string line;
    double first = 1e300, last = 0, seconds = 0, cpu = 0;
    std::vector<double> mib;
    while (std::getline(in, line)) {
        const json j = json::parse(line, nullptr, false);
        if (!j.is_object()) continue;
        if (j.value("status", "") != "ok") {
            ++f.failed;
            continue;
        }
        ++f.ok;
        first = std::min(first, parse_time(j["started"]));
        last = std::max(last, parse_time(j["finished"]));
        seconds += j["seconds"].get<double>();
        cpu += j["cpu_seconds"].get<double>();
        mib.push_back(j["peak_memory_mib"].get<double>());
    }
    if (!f.ok) return f;
    std::sort(mib.begin(), mib.end());
    f.span = last - first;
    f.heads_per_hour = 3600.0 * f.ok / std::max(f.span, 1e-9);
    f.mean_seconds = seconds / f.ok;
    f.mean_cpu = cpu / f.ok;
    f.median_mib = mib.size() % 2 ? mib[mib.size() / 2] : 0.5 * (mib[mib.size() / 2 - 1] + mib[mib.size() / 2]);
    f.max_mib = mib.back();
    return f;
}

void print(const char* name, const Figures& f) {
    std::printf("%-44s %4d %10.1f s %10.0f %10.2f s %10.2f s %10.0f %8.0f MiB %8.0f MiB\n", name, f.ok, f.span,
                f.heads_per_hour, f.mean_seconds, f.mean_cpu, 3600.0 / std::max(f.mean_cpu, 1e-9), f.median_mib,
                f.max_mib);
}

// The 1-minute load average (how loaded the machine was while it measured).
double load_average() {
    double l[1] = {0};
    return getloadavg(l, 1) == 1 ? l[0] : -1;
}

}  // namespace

int main(int argc, char** argv) {
    int rows = 4, nodes = 8000;
    double voxel = 1.2, slice = 1.5;
    std::string scan, landmarks, keep;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--rows") rows = std::max(1, std::stoi(next()));
        else if (a == "--nodes") nodes = std::stoi(next());
        else if (a == "--voxel-mm") voxel = std::stod(next());
        else if (a == "--slice-mm") slice = std::stod(next());
        else if (a == "--scan") scan = fs::absolute(next()).string();
        else if (a == "--landmarks") landmarks = fs::absolute(next()).string();
        else if (a == "--keep") keep = next();
        else {
            std::fprintf(stderr, "usage: mimik-batch-bench [--rows 4] [--nodes 8000] [--voxel-mm 1.2] "
                                 "[--slice-mm 1.5] [--scan FILE --landmarks FILE] [--keep DIR]\n");
            return a == "--help" ? 0 : 2;
        }
    }
    const fs::path dir = keep.empty() ? fs::temp_directory_path() / ("mimik-batch-bench-" + std::to_string(getpid()))
                                      : fs::path(keep);
    fs::remove_all(dir);
    std::string manifest;
    for (int r = 0; r < rows; ++r) {
        json row = {{"input", "phantom"}, {"output", "out/phantom" + std::to_string(r) + ".mimik"},
                    {"options", {{"nodes", nodes}, {"phantom_voxel_mm", voxel}, {"phantom_slice_mm", slice}}}};
        manifest += row.dump() + "\n";
        if (!scan.empty()) {
            json s = {{"input", scan}, {"output", "out/scan" + std::to_string(r) + ".mimik"},
                      {"options", {{"nodes", nodes}}}};
            if (!landmarks.empty()) s["landmarks"] = landmarks;
            manifest += s.dump() + "\n";
        }
    }
    for (const char* run : {"A", "B"}) {
        fs::create_directories(dir / run);
        std::ofstream(dir / run / "heads.jsonl") << manifest;
    }
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    std::printf("mimik-batch-bench: %d rows (phantom, %d nodes, CT %.2g x %.2g mm%s), %ld cores, load average %.1f\n",
                int(rows * (scan.empty() ? 1 : 2)), nodes, voxel, slice, scan.empty() ? "" : "; and the scan", cores,
                load_average());
    std::fflush(stdout);

    // A: one shard, two threads per bake.
    const int a_code = [&] {
        const pid_t pid = start({"-q", "batch", "heads.jsonl", "--threads", "2"}, dir / "A", dir / "A" / "log");
        int st = 0;
        waitpid(pid, &st, 0);
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }();
    // B: two shards side by side, one thread per bake.
    std::vector<pid_t> pids;
    for (int s = 0; s < 2; ++s)
        pids.push_back(start({"-q", "batch", "heads.jsonl", "--shard", std::to_string(s) + "/2", "--threads", "1"},
                             dir / "B", dir / "B" / ("log" + std::to_string(s))));
    int b_code = 0;
    for (pid_t pid : pids) {
        int st = 0;
        waitpid(pid, &st, 0);
        b_code = std::max(b_code, WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
    }
    const Figures a = figures(dir / "A" / "heads.results.jsonl");
    const Figures b = figures(dir / "B" / "heads.results.jsonl");
    std::printf("%-44s %4s %12s %10s %12s %12s %10s %12s %12s\n", "configuration", "ok", "wall", "heads/h",
                "s per bake", "CPU s/bake", "heads/core-h", "peak median", "peak max");
    print("A  1 shard,  --threads 2 (reference)", a);
    print("B  2 shards side by side, --threads 1 each", b);
    std::printf("B / A heads per hour: %.2fx\n", a.heads_per_hour > 0 ? b.heads_per_hour / a.heads_per_hour : 0.0);
    std::printf("load average at the end: %.1f (%ld cores; above that, every bake got a share of a core)\n",
                load_average(), cores);
    if (a_code || b_code || a.failed || b.failed)
        std::printf("warning: failed rows or runs (exit %d, %d); see %s\n", a_code, b_code, dir.c_str());
    if (keep.empty()) fs::remove_all(dir);
    return a_code || b_code ? 1 : 0;
}
