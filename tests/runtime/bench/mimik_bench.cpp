// mimik-bench: per-frame cost of mimik_blend for each encoding and SIMD path,
// next to two references measured in the same run:
//   naive  a scalar loop over a float32 array of structs {rest[3]; u[6][3]}
//          (speed-up = naive time / blend time)
//   memcpy a plain copy of as many bytes as the blend reads (rest + the
//          active fields in their encoding): ratio = blend time / memcpy time
//          (memcpy reads and writes N bytes; the blend reads N and writes the
//          12 bytes per node of the output)
//   read   a plain read of the same N bytes (a vectorisable sum of 64-bit
//          words), the floor for any blend: ratio = blend time / read time
// Cases: 20 000 nodes x 6 emotions with all weights non-zero and a 2-of-6
// mix, and 200 000 nodes x 6 emotions; then blend + normals (recomputed from
// the surface, and blended normal deltas); then a face tracker's frame:
// 20 000 nodes x 52 blendshapes, most weights near 0, through
// mimik_blend_terms on sparse fields against the dense reference (the same
// fields stored whole: a vectorised axpy per field over every node, and
// mimik_blend over the dense file).
//
// Usage: mimik-bench [--smoke]     (--smoke: tiny sizes, one repetition)
//        mimik-bench FILE.mimik    (a baked face: blend and normal costs, and
//                                   the angle between blended-delta and
//                                   recomputed normals)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "../test_builder.hpp"
#include "mimik.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Settings {
    bool smoke = false;
    double min_batch_seconds = 0.002; // each timing batch runs at least this long (short:
                                      // fits in one time slice on a busy machine)
    int batches = 31;                 // best of this many batches
};

// Best time per call (seconds) of fn over several batches.
template <class Fn>
double time_per_call(const Settings& s, Fn&& fn) {
    fn();  // warm caches
    int calls = 1;
    if (!s.smoke) {
        for (;;) {
            const auto t0 = Clock::now();
            for (int i = 0; i < calls; ++i) fn();
            const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
            if (dt >= s.min_batch_seconds) break;
            calls *= 2;
        }
    }
    double best = 1e30;
    for (int b = 0; b < (s.smoke ? 1 : s.batches); ++b) {
        const auto t0 = Clock::now();
        for (int i = 0; i < calls; ++i) fn();
        best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count() / calls);
    }
    return best;
}

struct NaiveNode {
    float rest[3];
    float u[6][3];
};

// The reference: what one writes without thinking about memory or SIMD.
// Vectorization is disabled so it stays the scalar loop it claims to be.
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-vectorize")))
#endif
void naive_blend(const NaiveNode* nodes, size_t n, const float* w, const int* active, int active_count,
                 float* out) {
#if defined(__clang__)
#pragma clang loop vectorize(disable)
#endif
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            float p = nodes[i].rest[c];
            for (int k = 0; k < active_count; ++k) p += w[active[k]] * nodes[i].u[active[k]][c];
            out[3 * i + c] = p;
        }
    }
}

volatile float g_sink;
volatile uint64_t g_sink_words;

// Reads n bytes (a multiple of 32) as fast as plain C allows.
uint64_t read_words(const uint64_t* p, size_t words) {
    uint64_t a = 0, b = 0, c = 0, d = 0;
    for (size_t i = 0; i + 4 <= words; i += 4) {
        a += p[i];
        b += p[i + 1];
        c += p[i + 2];
        d += p[i + 3];
    }
    return a ^ b ^ c ^ d;
}

struct Case {
    const char* label;
    uint32_t nodes;
    std::vector<float> weights;
};

std::vector<uint8_t> build_face(uint32_t nodes, uint32_t encoding, bool normal_deltas) {
    const uint32_t nx = nodes >= 1000 ? 200 : 10;
    mtest::File f = mtest::grid(nx, nodes / nx);
    for (int e = 0; e < 6; ++e) {
        mtest::Field fl = mtest::wave_field("emotion" + std::to_string(e), nodes, encoding, 5.0f + e,
                                            0.7f * e, [](uint32_t) { return false; });
        if (normal_deltas) {
            fl.normal_deltas.resize(fl.values.size());
            for (size_t i = 0; i < fl.values.size(); ++i) fl.normal_deltas[i] = 0.02f * fl.values[i];
        }
        f.fields.push_back(fl);
    }
    if (normal_deltas) {
        f.normals.resize(size_t(nodes) * 3, 0.0f);
        for (uint32_t i = 0; i < nodes; ++i) f.normals[size_t(i) * 3 + 2] = 1.0f;
    }
    return mtest::build(f);
}

struct Loaded {
    explicit Loaded(const std::vector<uint8_t>& bytes) {
        storage = static_cast<uint8_t*>(std::aligned_alloc(64, (bytes.size() + 63) & ~size_t(63)));
        std::memcpy(storage, bytes.data(), bytes.size());
        const mimik_result r = mimik_load_memory(storage, bytes.size(), nullptr, &a);
        if (r != MIMIK_SUCCESS) {
            std::fprintf(stderr, "mimik-bench: load failed: %s\n", mimik_result_string(r));
            std::exit(1);
        }
    }
    ~Loaded() {
        mimik_free(a);
        std::free(storage);
    }
    Loaded(const Loaded&) = delete;
    Loaded& operator=(const Loaded&) = delete;
    uint8_t* storage = nullptr;
    mimik_avatar* a = nullptr;
};

const char* encoding_label(uint32_t e) {
    return e == mtest::kFloat32 ? "float32" : e == mtest::kFloat16 ? "float16" : "int16";
}

double blend_time(const Settings& s, const mimik_avatar* a, const std::vector<float>& w, mimik_simd simd,
                  std::vector<float>& out, std::vector<float>* normals, mimik_normals mode) {
    mimik_blend_desc d{};
    d.weights = w.data();
    d.weight_count = uint32_t(w.size());
    d.positions = out.data();
    d.positions_count = out.size();
    if (normals) {
        d.normals = normals->data();
        d.normals_count = normals->size();
        d.normal_mode = mode;
    }
    d.simd = simd;
    return time_per_call(s, [&] {
        if (mimik_blend(a, &d) != MIMIK_SUCCESS) std::abort();
        g_sink = out[out.size() / 2];
    });
}

void run_case(const Settings& s, const Case& c) {
    const uint32_t n = c.nodes;
    int active[6], active_count = 0;
    for (int e = 0; e < 6; ++e)
        if (c.weights[e] != 0.0f) active[active_count++] = e;

    // Naive reference over the same values (float32).
    std::vector<NaiveNode> aos(n);
    {
        mtest::File tmp;
        for (uint32_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) aos[i].rest[k] = float(i % 200) + k;
        for (int e = 0; e < 6; ++e) {
            const mtest::Field fl = mtest::wave_field("", n, mtest::kFloat32, 5.0f + e, 0.7f * e,
                                                      [](uint32_t) { return false; });
            for (uint32_t i = 0; i < n; ++i)
                for (int k = 0; k < 3; ++k) aos[i].u[e][k] = fl.values[size_t(i) * 3 + k];
        }
    }
    std::vector<float> out(size_t(n) * 3);
    auto time_naive = [&] {
        return time_per_call(s, [&] {
            naive_blend(aos.data(), n, c.weights.data(), active, active_count, out.data());
            g_sink = out[out.size() / 2];
        });
    };
    // The reference is timed again between the encodings and the best time
    // kept, so a burst of load from other processes does not skew the ratios.
    double naive = time_naive();

    std::printf("\n%s: %u nodes, %d of 6 emotions active\n", c.label, n, active_count);
    struct Row {
        uint32_t enc;
        mimik_simd simd;
        double t, copy, read;
        size_t moved;
    };
    std::vector<Row> rows;
    for (uint32_t enc : {mtest::kFloat32, mtest::kFloat16, mtest::kInt16}) {
        naive = std::min(naive, time_naive());
        Loaded face(build_face(n, enc, false));
        const size_t esize = enc == mtest::kFloat32 ? 4 : 2;
        const size_t read_bytes = size_t(n) * 12 + size_t(active_count) * n * 3 * esize;
        const size_t moved_bytes = read_bytes + size_t(n) * 12;
        std::vector<uint8_t> src(read_bytes, 1), dst(read_bytes);
        const double copy = time_per_call(s, [&] {
            std::memcpy(dst.data(), src.data(), read_bytes);
            g_sink = float(dst[read_bytes / 2]);
        });
        std::vector<uint64_t> words(read_bytes / 8, 3);
        const double read = time_per_call(s, [&] { g_sink_words = read_words(words.data(), words.size()); });
        for (mimik_simd simd : {MIMIK_SIMD_SCALAR, MIMIK_SIMD_SSE2, MIMIK_SIMD_AVX2, MIMIK_SIMD_NEON}) {
            if (!mimik_simd_supported(simd)) continue;
            const double t = blend_time(s, face.a, c.weights, simd, out, nullptr, MIMIK_NORMALS_NONE);
            rows.push_back({enc, simd, t, copy, read, moved_bytes});
        }
    }
    naive = std::min(naive, time_naive());
    std::printf("  naive AoS float32 loop: %9.1f us/frame (best of all rounds)\n", naive * 1e6);
    std::printf("  %-8s %-9s %10s %8s %10s %11s %10s %9s %8s\n", "encoding", "path", "us/frame",
                "GB/s", "vs naive", "memcpy us", "vs memcpy", "read us", "vs read");
    for (const Row& r : rows)
        std::printf("  %-8s %-9s %10.1f %8.2f %9.2fx %11.1f %9.2fx %9.1f %7.2fx\n", encoding_label(r.enc),
                    mimik_simd_name(r.simd), r.t * 1e6, r.moved / r.t * 1e-9, naive / r.t, r.copy * 1e6,
                    r.t / r.copy, r.read * 1e6, r.t / r.read);
}

void run_normals(const Settings& s, uint32_t n) {
    std::printf("\nblend + normals: %u nodes, 6 of 6 emotions, best path (%s)\n", n,
                mimik_simd_name(mimik_simd_best()));
    std::printf("  %-8s %12s %16s %14s %16s %14s\n", "encoding", "blend us", "+recompute us",
                "normals only", "+blend deltas us", "deltas only");
    const std::vector<float> w = {0.3f, 0.2f, 0.1f, 0.4f, 0.25f, 0.15f};
    for (uint32_t enc : {mtest::kFloat32, mtest::kInt16}) {
        Loaded face(build_face(n, enc, true));
        std::vector<float> out(size_t(n) * 3), nr(size_t(n) * 3);
        const double blend = blend_time(s, face.a, w, MIMIK_SIMD_AUTO, out, nullptr, MIMIK_NORMALS_NONE);
        const double recompute =
            blend_time(s, face.a, w, MIMIK_SIMD_AUTO, out, &nr, MIMIK_NORMALS_RECOMPUTE);
        const double deltas = blend_time(s, face.a, w, MIMIK_SIMD_AUTO, out, &nr, MIMIK_NORMALS_BLEND);
        std::printf("  %-8s %12.1f %16.1f %14.1f %16.1f %14.1f\n", encoding_label(enc), blend * 1e6,
                    recompute * 1e6, (recompute - blend) * 1e6, deltas * 1e6, (deltas - blend) * 1e6);
    }
}

void run_load(const Settings& s, uint32_t n) {
    std::printf("\nload (validate) a %u-node face with 6 float32 emotions\n", n);
    const std::vector<uint8_t> bytes = build_face(n, mtest::kFloat32, false);
    uint8_t* buf = static_cast<uint8_t*>(std::aligned_alloc(64, (bytes.size() + 63) & ~size_t(63)));
    std::memcpy(buf, bytes.data(), bytes.size());
    const struct {
        const char* label;
        uint32_t flags;
    } modes[] = {{"zero-copy, checksum verified", 0},
                 {"zero-copy, checksum skipped", MIMIK_LOAD_SKIP_CHECKSUM},
                 {"copy, checksum verified", MIMIK_LOAD_COPY}};
    for (const auto& m : modes) {
        mimik_load_desc desc{};
        desc.flags = m.flags;
        const double t = time_per_call(s, [&] {
            mimik_avatar* a = nullptr;
            if (mimik_load_memory(buf, bytes.size(), &desc, &a) != MIMIK_SUCCESS) std::abort();
            mimik_free(a);
        });
        std::printf("  %-30s %8.1f us  (%.2f GB/s of file)\n", m.label, t * 1e6, bytes.size() / t * 1e-9);
    }
    std::free(buf);
}

double terms_time(const Settings& s, const mimik_avatar* a, const std::vector<mimik_term>& terms,
                  mimik_simd simd, float skip_below, std::vector<float>& out) {
    mimik_blend_terms_desc d{};
    d.terms = terms.data();
    d.term_count = uint32_t(terms.size());
    d.skip_below = skip_below;
    d.positions = out.data();
    d.positions_count = out.size();
    d.simd = simd;
    return time_per_call(s, [&] {
        if (mimik_blend_terms(a, &d) != MIMIK_SUCCESS) std::abort();
        g_sink = out[out.size() / 2];
    });
}

// The dense reference: every field decoded to float32 over every node, one
// axpy per field (vectorised by the compiler), out = rest + sum w u.
void dense_blend(const float* rest, const std::vector<std::vector<float>>& fields, const float* w,
                 size_t values, float* out) {
    std::memcpy(out, rest, values * sizeof(float));
    for (size_t f = 0; f < fields.size(); ++f) {
        const float wf = w[f], *u = fields[f].data();
        for (size_t i = 0; i < values; ++i) out[i] += wf * u[i];
    }
}

// A typical tracker frame for 52 shapes: six clear expressions (a blink, a
// smile, a talking jaw), the other coefficients the small non-zero noise a
// tracker reports (0..0.04), two exactly 0.
std::vector<float> tracker_frame(uint32_t shapes) {
    std::vector<float> w(shapes);
    uint32_t r = 12345;
    for (uint32_t i = 0; i < shapes; ++i) {
        r = r * 1103515245u + 12345u;
        w[i] = 0.04f * float((r >> 8) & 0xffff) / 65535.0f;
    }
    const uint32_t clear[6] = {0, 7, 23, 24, 14, 17};
    const float value[6] = {0.9f, 0.85f, 0.45f, 0.4f, 0.3f, 0.35f};
    for (int k = 0; k < 6; ++k) w[clear[k] % shapes] = value[k];
    w[shapes - 1] = 0.0f;
    w[shapes / 2] = 0.0f;
    return w;
}

// 52 localised fields on a 200 x 100 grid (1.5 mm spacing, 300 x 150 mm):
// Gaussian bumps of 2-8 mm and 8-30 mm radius at face-like places (eyes,
// brows, mouth, jaw, cheeks), cut where below 0.01 mm as the writer stores
// them (blocks within the error bound of zero are not stored).
mtest::File tracker_face(uint32_t nodes, uint32_t shapes, uint32_t encoding, bool sparse) {
    const uint32_t nx = 200, ny = nodes / nx;
    mtest::File f = mtest::grid(nx, ny);
    for (float& v : f.positions) v *= 0.75f;
    const float W = 0.75f * 2.0f * float(nx - 1), H = 0.75f * 2.0f * float(ny - 1);
    const float places[8][2] = {{0.38f, 0.62f}, {0.62f, 0.62f}, {0.36f, 0.75f}, {0.64f, 0.75f},
                                {0.50f, 0.30f}, {0.50f, 0.15f}, {0.32f, 0.42f}, {0.68f, 0.42f}};
    for (uint32_t k = 0; k < shapes; ++k) {
        mtest::Field fl;
        fl.kind = MIMIK_FIELD_BLENDSHAPE;
        fl.encoding = encoding;
        fl.sparse = sparse;
        fl.name = "shape" + std::to_string(k);
        fl.values.resize(size_t(nodes) * 3);
        const float cx = places[k % 8][0] * W, cy = places[k % 8][1] * H;
        const float radius = 8.0f + float((k * 7) % 23), amp = 2.0f + float((k * 5) % 7);
        for (uint32_t i = 0; i < nodes; ++i) {
            const float x = f.positions[3 * size_t(i)], y = f.positions[3 * size_t(i) + 1];
            const float g = amp * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius));
            if (g < 0.01f) continue;
            fl.values[3 * size_t(i) + 1] = 0.3f * g;
            fl.values[3 * size_t(i) + 2] = g;
        }
        f.fields.push_back(fl);
    }
    return f;
}

void run_tracker(const Settings& s, uint32_t n) {
    const uint32_t shapes = 52;
    const std::vector<float> w = tracker_frame(shapes);
    std::vector<mimik_term> terms;
    for (uint32_t k = 0; k < shapes; ++k) terms.push_back({MIMIK_FIELD_BLENDSHAPE, k, w[k]});
    int near_zero = 0;
    for (float x : w) near_zero += x < 0.05f;
    std::printf("\ntracker frame: %u nodes x %u blendshapes, %d weights below 0.05 (2 exactly 0)\n", n,
                shapes, near_zero);
    std::vector<float> out(size_t(n) * 3);
    for (uint32_t enc : {mtest::kFloat32, mtest::kInt16}) {
        Loaded sparse(mtest::build(tracker_face(n, shapes, enc, true)));
        Loaded dense(mtest::build(tracker_face(n, shapes, enc, false)));
        uint64_t stored = 0, blocks = 0;
        std::vector<std::vector<float>> fields(shapes, std::vector<float>(size_t(n) * 3));
        for (uint32_t k = 0; k < shapes; ++k) {
            mimik_field_info info;
            mimik_field_info_get(sparse.a, MIMIK_FIELD_BLENDSHAPE, k, &info);
            stored += info.stored_blocks;
            blocks += info.block_count;
            mimik_field_decode(sparse.a, MIMIK_FIELD_BLENDSHAPE, k, fields[k].data(), fields[k].size());
        }
        const float* rest = mimik_rest_positions(sparse.a);
        auto time_dense = [&] {
            return time_per_call(s, [&] {
                dense_blend(rest, fields, w.data(), out.size(), out.data());
                g_sink = out[out.size() / 2];
            });
        };
        double reference = time_dense();
        std::printf("  %s: %.1f %% of the blocks stored (%llu of %llu)\n", encoding_label(enc),
                    100.0 * double(stored) / double(blocks), (unsigned long long)stored,
                    (unsigned long long)blocks);
        struct Row {
            const char* what;
            mimik_simd simd;
            double t;
        };
        std::vector<Row> rows;
        for (mimik_simd simd : {MIMIK_SIMD_SCALAR, MIMIK_SIMD_SSE2, MIMIK_SIMD_AVX2, MIMIK_SIMD_NEON}) {
            if (!mimik_simd_supported(simd)) continue;
            reference = std::min(reference, time_dense());
            std::vector<float> wd = w;
            mimik_blend_desc d{};
            d.kind = MIMIK_FIELD_BLENDSHAPE;
            d.weights = wd.data();
            d.weight_count = shapes;
            d.positions = out.data();
            d.positions_count = out.size();
            d.simd = simd;
            rows.push_back({"dense file, mimik_blend", simd, time_per_call(s, [&] {
                                if (mimik_blend(dense.a, &d) != MIMIK_SUCCESS) std::abort();
                                g_sink = out[out.size() / 2];
                            })});
            rows.push_back({"sparse, mimik_blend_terms", simd, terms_time(s, sparse.a, terms, simd, 0.0f, out)});
            rows.push_back({"sparse, skip_below 0.01 mm", simd, terms_time(s, sparse.a, terms, simd, 0.01f, out)});
        }
        reference = std::min(reference, time_dense());
        std::printf("    dense reference (float32 axpy per field over all nodes): %9.1f us/frame\n",
                    reference * 1e6);
        for (const Row& r : rows)
            std::printf("    %-28s %-9s %9.1f us/frame  %6.2fx faster than the dense reference\n", r.what,
                        mimik_simd_name(r.simd), r.t * 1e6, reference / r.t);
    }
}

int run_bytes(const Settings& s, const char* path, const std::vector<uint8_t>& bytes) {
    Loaded face(bytes);
    const mimik_avatar* a = face.a;
    const uint32_t n = mimik_node_count(a), ne = mimik_emotion_count(a);
    bool deltas = mimik_rest_normals(a) != nullptr;
    std::printf("%s: %u nodes, %u triangles, %u emotions, %zu bytes\n", path, n, mimik_triangle_count(a), ne,
                bytes.size());
    // Every field a client blends: its blocks stored, and the share of nodes
    // that move by more than the field's error bound (what sparsity can save).
    // ... and the triangles the field turns over at weight 1 (face normal
    // against its rest normal: the surface folds through itself there, and no
    // linear blend of normal deltas follows a normal that turns by ~180
    // degrees; the worst nodes of the accuracy figures below sit there).
    std::vector<float> decoded(size_t(n) * 3), moved(size_t(n) * 3);
    const float* rest = mimik_rest_positions(a);
    const uint32_t* tris = mimik_triangles(a);
    auto turned_over = [&](const float* p) {
        uint32_t count = 0;
        for (uint32_t t = 0; t < mimik_triangle_count(a); ++t) {
            double r[3], q[3];
            for (int which = 0; which < 2; ++which) {
                const float* x = which ? p : rest;
                const float *a0 = x + 3 * size_t(tris[3 * t]), *a1 = x + 3 * size_t(tris[3 * t + 1]),
                            *a2 = x + 3 * size_t(tris[3 * t + 2]);
                const double u[3] = {a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]};
                const double v[3] = {a2[0] - a0[0], a2[1] - a0[1], a2[2] - a0[2]};
                double* o = which ? q : r;
                o[0] = u[1] * v[2] - u[2] * v[1];
                o[1] = u[2] * v[0] - u[0] * v[2];
                o[2] = u[0] * v[1] - u[1] * v[0];
            }
            count += r[0] * q[0] + r[1] * q[1] + r[2] * q[2] < 0;
        }
        return count;
    };
    uint32_t folding_fields = 0;
    for (mimik_field_kind kind : {MIMIK_FIELD_EMOTION, MIMIK_FIELD_ACTION_UNIT, MIMIK_FIELD_BLENDSHAPE}) {
        for (uint32_t e = 0; e < mimik_field_count(a, kind); ++e) {
            mimik_field_info info;
            mimik_field_info_get(a, kind, e, &info);
            if (kind == MIMIK_FIELD_EMOTION) deltas = deltas && info.has_normal_deltas;
            mimik_field_decode(a, kind, e, decoded.data(), decoded.size());
            uint32_t moving = 0;
            for (uint32_t i = 0; i < n; ++i)
                moving += std::fabs(decoded[3 * size_t(i)]) > info.max_error ||
                          std::fabs(decoded[3 * size_t(i) + 1]) > info.max_error ||
                          std::fabs(decoded[3 * size_t(i) + 2]) > info.max_error;
            for (size_t i = 0; i < moved.size(); ++i) moved[i] = rest[i] + decoded[i];
            const uint32_t over = turned_over(moved.data());
            folding_fields += over > 0;
            std::printf("  %-20s %s, %u/%u blocks, %5.1f %% of the nodes move > %.3g mm, max %.2f mm%s, "
                        "%u triangles turned over at 1\n",
                        info.name,
                        info.encoding == MIMIK_ENCODING_FLOAT32   ? "float32"
                        : info.encoding == MIMIK_ENCODING_FLOAT16 ? "float16"
                                                                  : "int16",
                        info.stored_blocks, info.block_count, 100.0 * moving / n, double(info.max_error),
                        double(info.max_abs), info.has_normal_deltas ? ", normal deltas" : "", over);
        }
    }
    std::printf("  %u fields turn triangles over at weight 1\n", folding_fields);
    if (ne == 0) return 0;
    std::vector<float> all(ne, 1.0f / float(ne)), two(ne, 0.0f);
    two[0] = 0.6f;
    if (ne > 1) two[1] = 0.4f;
    std::vector<float> out(size_t(n) * 3), nr(size_t(n) * 3), nb(size_t(n) * 3);
    std::printf("  %-9s %14s %14s\n", "path", "all us/frame", "2-mix us/frame");
    for (mimik_simd simd : {MIMIK_SIMD_SCALAR, MIMIK_SIMD_SSE2, MIMIK_SIMD_AVX2, MIMIK_SIMD_NEON}) {
        if (!mimik_simd_supported(simd)) continue;
        std::printf("  %-9s %14.1f %14.1f\n", mimik_simd_name(simd),
                    blend_time(s, a, all, simd, out, nullptr, MIMIK_NORMALS_NONE) * 1e6,
                    blend_time(s, a, two, simd, out, nullptr, MIMIK_NORMALS_NONE) * 1e6);
    }
    std::printf("  blend + recomputed normals: %.1f us\n",
                blend_time(s, a, all, MIMIK_SIMD_AUTO, out, &nr, MIMIK_NORMALS_RECOMPUTE) * 1e6);
    if (!deltas) {
        std::printf("  (no normal deltas in this file)\n");
        return 0;
    }
    std::printf("  blend + blended normal deltas: %.1f us\n",
                blend_time(s, a, all, MIMIK_SIMD_AUTO, out, &nb, MIMIK_NORMALS_BLEND) * 1e6);
    // Accuracy of the blended deltas against the normals of the blended surface.
    auto angles = [&](const std::vector<float>& ref, const std::vector<float>& got, double* mean, double* worst) {
        double sum = 0;
        uint32_t counted = 0;
        *worst = 0;
        for (uint32_t i = 0; i < n; ++i) {
            const float* p = &ref[3 * size_t(i)];
            const float* q = &got[3 * size_t(i)];
            if (p[0] == 0 && p[1] == 0 && p[2] == 0) continue;
            const double dot = double(p[0]) * q[0] + double(p[1]) * q[1] + double(p[2]) * q[2];
            const double cx = double(p[1]) * q[2] - double(p[2]) * q[1];
            const double cy = double(p[2]) * q[0] - double(p[0]) * q[2];
            const double cz = double(p[0]) * q[1] - double(p[1]) * q[0];
            // atan2(|p x q|, p . q): accurate for small angles, unlike acos.
            const double deg = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) * 180.0 / 3.14159265358979;
            sum += deg;
            *worst = std::max(*worst, deg);
            ++counted;
        }
        *mean = counted ? sum / counted : 0.0;
    };
    {
        std::vector<float> rest_recomputed(size_t(n) * 3);
        mimik_compute_normals(a, mimik_rest_positions(a), rest_recomputed.data(), rest_recomputed.size());
        const std::vector<float> stored(mimik_rest_normals(a), mimik_rest_normals(a) + size_t(n) * 3);
        double mean, worst;
        angles(rest_recomputed, stored, &mean, &worst);
        std::printf("  normals, rest: stored vs recomputed: mean %.4f deg, max %.4f deg\n", mean, worst);
    }
    auto compare = [&](const char* label, const std::vector<mimik_term>& terms) {
        mimik_blend_terms_desc d{};
        d.terms = terms.data();
        d.term_count = uint32_t(terms.size());
        d.positions = out.data();
        d.positions_count = out.size();
        d.normals = nr.data();
        d.normals_count = nr.size();
        d.normal_mode = MIMIK_NORMALS_RECOMPUTE;
        mimik_blend_terms(a, &d);
        d.normals = nb.data();
        d.normal_mode = MIMIK_NORMALS_BLEND;
        mimik_blend_terms(a, &d);
        double mean, worst;
        angles(nr, nb, &mean, &worst);
        std::printf("  normals, %-26s blended deltas vs recomputed: mean %.3f deg, max %.3f deg\n", label, mean,
                    worst);
    };
    for (uint32_t e = 0; e < ne; ++e) {
        char label[64];
        std::snprintf(label, sizeof label, "%s at 1", mimik_emotion_name(a, e));
        compare(label, {{MIMIK_FIELD_EMOTION, e, 1.0f}});
        std::snprintf(label, sizeof label, "%s at 0.5", mimik_emotion_name(a, e));
        compare(label, {{MIMIK_FIELD_EMOTION, e, 0.5f}});
    }
    {
        std::vector<mimik_term> mix;
        for (uint32_t e = 0; e < ne; ++e) mix.push_back({MIMIK_FIELD_EMOTION, e, 1.0f / float(ne)});
        compare("equal mix of the emotions", mix);
        uint32_t h = 0, su = 0;
        if (mimik_find_emotion(a, "happiness", &h) == MIMIK_SUCCESS &&
            mimik_find_emotion(a, "surprise", &su) == MIMIK_SUCCESS)
            compare("70 % happiness + 30 % surprise", {{MIMIK_FIELD_EMOTION, h, 0.7f}, {MIMIK_FIELD_EMOTION, su, 0.3f}});
    }
    const uint32_t nb_shapes = mimik_field_count(a, MIMIK_FIELD_BLENDSHAPE);
    if (nb_shapes > 0) {
        // The tracker frame of the synthetic case on the file's blendshapes: its
        // noise by index, its six clear expressions by their ARKit names (a file
        // stores only the shapes its FACS table can build, so an index names a
        // different shape from file to file).
        std::vector<float> w = tracker_frame(nb_shapes);
        const char* clear_names[6] = {"eyeBlinkLeft",    "eyeBlinkRight", "mouthSmileLeft",
                                      "mouthSmileRight", "jawForward",    "jawOpen"};
        const uint32_t clear_index[6] = {0, 7, 23, 24, 14, 17};
        const float clear_value[6] = {0.9f, 0.85f, 0.45f, 0.4f, 0.3f, 0.35f};
        for (int c = 0; c < 6; ++c) w[clear_index[c] % nb_shapes] = 0.02f;  // noise where the index put them
        for (int c = 0; c < 6; ++c) {
            uint32_t k = 0;
            if (mimik_find_field(a, MIMIK_FIELD_BLENDSHAPE, clear_names[c], &k) == MIMIK_SUCCESS) w[k] = clear_value[c];
        }
        std::vector<mimik_term> frame, all_one;
        for (uint32_t k = 0; k < nb_shapes; ++k) {
            frame.push_back({MIMIK_FIELD_BLENDSHAPE, k, w[k]});
            all_one.push_back({MIMIK_FIELD_BLENDSHAPE, k, 1.0f});
        }
        compare("a tracker frame", frame);
        uint64_t stored = 0, blocks = 0;
        for (uint32_t k = 0; k < nb_shapes; ++k) {
            mimik_field_info info;
            mimik_field_info_get(a, MIMIK_FIELD_BLENDSHAPE, k, &info);
            stored += info.stored_blocks;
            blocks += info.block_count;
        }
        // Cost of that frame against the dense reference (every blendshape
        // decoded to float32 over every node, one axpy each), same run.
        std::vector<std::vector<float>> dense(nb_shapes, std::vector<float>(size_t(n) * 3));
        for (uint32_t k = 0; k < nb_shapes; ++k)
            mimik_field_decode(a, MIMIK_FIELD_BLENDSHAPE, k, dense[k].data(), dense[k].size());
        double reference = 1e30;
        auto time_dense = [&] {
            return time_per_call(s, [&] {
                dense_blend(mimik_rest_positions(a), dense, w.data(), out.size(), out.data());
                g_sink = out[out.size() / 2];
            });
        };
        reference = time_dense();
        const double sparse = terms_time(s, a, frame, MIMIK_SIMD_AUTO, 0.0f, out);
        const double skipping = terms_time(s, a, frame, MIMIK_SIMD_AUTO, 0.01f, out);
        reference = std::min(reference, time_dense());
        std::printf("  tracker frame over %u blendshapes (%.1f %% of their blocks stored): dense reference %.1f us, "
                    "mimik_blend_terms %.1f us (%.2fx), with skip_below 0.01 mm %.1f us (%.2fx)\n",
                    nb_shapes, 100.0 * double(stored) / double(blocks), reference * 1e6, sparse * 1e6,
                    reference / sparse, skipping * 1e6, reference / skipping);
    }
    return 0;
}

int run_file(const Settings& s, const char* path) {
    std::FILE* f = std::fopen(path, "rb");
    if (!f) {
        std::fprintf(stderr, "mimik-bench: cannot open %s\n", path);
        return 1;
    }
    std::vector<uint8_t> bytes;
    uint8_t chunk[65536];
    size_t got;
    while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) bytes.insert(bytes.end(), chunk, chunk + got);
    std::fclose(f);
    return run_bytes(s, path, bytes);
}

// A synthetic face-sized patch (200 x 100 nodes, 1.5 mm spacing) with six
// smooth Gaussian bumps of 4-9 mm as emotions, and exact normal deltas
// (normals of the fully displaced surface minus rest normals, computed by
// the runtime itself): how far blended deltas are from recomputed normals.
void run_normal_accuracy(const Settings& s) {
    const uint32_t nx = 200, ny = s.smoke ? 10 : 100, n = nx * ny;
    mtest::File f = mtest::grid(nx, ny);
    for (float& v : f.positions) v *= 0.75f;
    for (int e = 0; e < 6; ++e) {
        mtest::Field fl;
        fl.name = "bump" + std::to_string(e);
        fl.values.resize(size_t(n) * 3);
        const float cx = 30.0f + 45.0f * float(e % 3) + 10.0f, cy = 30.0f + 60.0f * float(e / 3) * (ny / 100.0f);
        for (uint32_t i = 0; i < n; ++i) {
            const float x = f.positions[3 * size_t(i)], y = f.positions[3 * size_t(i) + 1];
            const float r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (25.0f * 25.0f);
            // Flushed below 2^-64 as mimik_write does (subnormals slow SIMD down).
            const float g = std::exp(-r2);
            const float h = g < 5.4e-20f ? 0.0f : (4.0f + float(e)) * g;
            fl.values[3 * size_t(i) + 0] = 0.2f * h;
            fl.values[3 * size_t(i) + 2] = h;
        }
        f.fields.push_back(fl);
    }
    // Rest normals and per-field normals through the runtime.
    std::vector<float> rest_n(size_t(n) * 3), full_n(size_t(n) * 3), pos(size_t(n) * 3);
    {
        Loaded plain(mtest::build(f));
        mimik_compute_normals(plain.a, mimik_rest_positions(plain.a), rest_n.data(), rest_n.size());
        f.normals = rest_n;
        for (int e = 0; e < 6; ++e) {
            std::vector<float> w(6, 0.0f);
            w[size_t(e)] = 1.0f;
            blend_time(Settings{true, 0, 1}, plain.a, w, MIMIK_SIMD_AUTO, pos, &full_n, MIMIK_NORMALS_RECOMPUTE);
            f.fields[size_t(e)].normal_deltas.resize(full_n.size());
            for (size_t k = 0; k < full_n.size(); ++k) {
                const float dn = full_n[k] - rest_n[k];
                f.fields[size_t(e)].normal_deltas[k] = std::fabs(dn) < 5.4e-20f ? 0.0f : dn;
            }
        }
    }
    std::printf("\nnormal deltas vs recomputed normals, synthetic %u-node patch with 4-9 mm bumps:\n", n);
    run_bytes(s, "synthetic", mtest::build(f));
}

}  // namespace

int main(int argc, char** argv) {
    Settings s;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--smoke") == 0) {
            s.smoke = true;
        } else if (argv[i][0] != '-' && i == argc - 1) {
            return run_file(s, argv[i]);
        } else {
            std::fprintf(stderr, "usage: mimik-bench [--smoke | FILE.mimik]\n");
            return 2;
        }
    }
    const uint32_t small = s.smoke ? 2000 : 20000, large = s.smoke ? 4000 : 200000;
    std::printf("mimik-bench: best SIMD path on this CPU: %s (times: best of %d batches)\n",
                mimik_simd_name(mimik_simd_best()), s.smoke ? 1 : s.batches);
    run_case(s, {"face, all weights non-zero", small, {0.3f, 0.2f, 0.1f, 0.4f, 0.25f, 0.15f}});
    run_case(s, {"face, typical 2-of-6 mix", small, {0.0f, 0.6f, 0.0f, 0.0f, 0.4f, 0.0f}});
    run_case(s, {"large mesh, all weights non-zero", large, {0.3f, 0.2f, 0.1f, 0.4f, 0.25f, 0.15f}});
    run_normals(s, small);
    run_tracker(s, small);
    run_load(s, small);
    run_normal_accuracy(s);
    return 0;
}
