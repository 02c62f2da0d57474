/*
 * edge_antialias.c - anti-aliasing as a pass over the finished image, after
 * the FXAA algorithm (T. Lottes, "FXAA", NVIDIA white paper, 2009; the
 * thresholds are its "high quality" settings): a pixel whose neighbourhood
 * has little luma contrast is kept; on an edge, the edge's direction is
 * found from luma second differences, the edge is followed both ways along
 * it to its ends, and the pixel is blended with its neighbour across the
 * edge by how far it lies from the nearer end (long, shallow steps become
 * ramps), at least by the sub-pixel estimate (thin features). All four
 * channels are blended alike, so alpha silhouettes are smoothed too. On
 * llvmpipe, where a frame's cost is per triangle, this costs a fraction of
 * drawing the pixels again (supersampling) or of a multisampled target.
 */
#include "render_internal.h"

#include <string.h>

/* FXAA's high-quality constants (luma in [0, 255]): a contrast below
 * max(kEdgeMin, local maximum / kEdgeRelativeInverse) is not an edge. */
static const int kEdgeMin = 16;              /* 1/16 */
static const int kEdgeRelativeInverse = 8;   /* 1/8 */
static const float kSubpixel = 0.75f;        /* share of the sub-pixel blend */
static const int kSearchSteps = 12;          /* pixels followed each way along an edge */

static int absi(int v) { return v < 0 ? -v : v; }

/* Rec. 601 luma of RGBA pixels, 0..255. */
static void luma_of(const uint8_t* src, size_t n, uint8_t* luma) {
    size_t i;
    for (i = 0; i < n; ++i, src += 4)
        luma[i] = (uint8_t)((77u * src[0] + 150u * src[1] + 29u * src[2] + 128u) >> 8);
}

/* 1 where the pixel's contrast with its four neighbours makes it an edge:
 * range >= kEdgeMin and range >= max / kEdgeRelativeInverse (in integers:
 * kEdgeRelativeInverse * range >= max). Borders repeat the border pixel. */
static uint8_t is_edge(int m, int n, int s, int e, int wv) {
    int lo = m, hi = m;
    lo = n < lo ? n : lo;
    lo = s < lo ? s : lo;
    lo = e < lo ? e : lo;
    lo = wv < lo ? wv : lo;
    hi = n > hi ? n : hi;
    hi = s > hi ? s : hi;
    hi = e > hi ? e : hi;
    hi = wv > hi ? wv : hi;
    return (uint8_t)((hi - lo >= kEdgeMin) & (kEdgeRelativeInverse * (hi - lo) >= hi));
}

static void edge_marks(const uint8_t* row, const uint8_t* up, const uint8_t* down, int w, uint8_t* marks) {
    int x;
    if (w == 1) {
        marks[0] = is_edge(row[0], up[0], down[0], row[0], row[0]);
        return;
    }
    marks[0] = is_edge(row[0], up[0], down[0], row[1], row[0]);
    for (x = 1; x + 1 < w; ++x) marks[x] = is_edge(row[x], up[x], down[x], row[x + 1], row[x - 1]);
    marks[w - 1] = is_edge(row[w - 1], up[w - 1], down[w - 1], row[w - 1], row[w - 2]);
}

static int marks_any8(const uint8_t* m) {
    uint64_t v;
    memcpy(&v, m, 8);
    return v != 0;
}

void mimik__edge_antialias(const uint8_t* src, uint32_t width, uint32_t height, uint8_t* luma,
                           uint8_t* dst) {
    const int w = (int)width, h = (int)height;
    int x, y;
    uint8_t* marks = luma + (size_t)width * height; /* one row, after the luma plane */
    luma_of(src, (size_t)width * height, luma);
    for (y = 0; y < h; ++y) {
        /* src rows go bottom to top, dst rows top to bottom. */
        const int up = y + 1 < h ? y + 1 : y, down = y > 0 ? y - 1 : y;
        const uint8_t* row = luma + (size_t)y * width;
        const uint8_t* row_up = luma + (size_t)up * width;
        const uint8_t* row_down = luma + (size_t)down * width;
        uint8_t* out = dst + (size_t)(h - 1 - y) * width * 4u;
        /* Most pixels are not on an edge: copy the row, mark the edge pixels
         * in one branch-free pass (the contrast test of the loop below, which
         * the compiler vectorises), then fix only the marked ones. */
        memcpy(out, src + (size_t)y * width * 4u, (size_t)width * 4u);
        edge_marks(row, row_up, row_down, w, marks);
        for (x = 0; x < w; ++x) {
            int left, right, m, n, s, e, wv;
            int lo, hi, range, horizontal, step_x, step_y, gradient, local, end_n, end_p, i;
            int dev_n = 0, dev_p = 0; /* the pair mean at each end, less the local mean */
            int nw, ne, sw, se;
            float blend, subpixel;
            const uint8_t* c;
            if (!marks[x]) {
                /* Skip runs of unmarked pixels eight at a time. */
                while (x + 8 < w && !marks_any8(marks + x + 1)) x += 8;
                continue;
            }
            left = x > 0 ? x - 1 : x;
            right = x + 1 < w ? x + 1 : x;
            m = row[x];
            n = row_up[x];
            s = row_down[x];
            e = row[right];
            wv = row[left];
            lo = m;
            hi = m;
            c = src + ((size_t)y * width + (size_t)x) * 4u;
            if (n < lo) lo = n;
            if (s < lo) lo = s;
            if (e < lo) lo = e;
            if (wv < lo) lo = wv;
            if (n > hi) hi = n;
            if (s > hi) hi = s;
            if (e > hi) hi = e;
            if (wv > hi) hi = wv;
            range = hi - lo;
            nw = row_up[left];
            ne = row_up[right];
            sw = row_down[left];
            se = row_down[right];
            /* An edge along x changes luma across rows (and vice versa). */
            horizontal = absi(nw - 2 * wv + sw) + 2 * absi(n - 2 * m + s) + absi(ne - 2 * e + se) >=
                         absi(nw - 2 * n + ne) + 2 * absi(wv - 2 * m + e) + absi(sw - 2 * s + se);
            {
                /* The side across the edge with the larger step. */
                const int a = horizontal ? n : wv, b = horizontal ? s : e;
                const int side = absi(a - m) >= absi(b - m) ? 1 : -1;
                const int other = side > 0 ? a : b;
                step_x = horizontal ? 0 : -side; /* west is -x; 'a' is west for vertical edges */
                step_y = horizontal ? side : 0;
                gradient = absi(other - m);
                local = (m + other + 1) / 2;
            }
            /* Follow the edge both ways: the pair (pixel, neighbour across)
             * until its mean leaves the local mean by a quarter of the step. */
            end_n = end_p = kSearchSteps;
            for (i = 1; i <= kSearchSteps; ++i) {
                const int px = horizontal ? x - i : x, py = horizontal ? y : y - i;
                int lm, lo2;
                if (px < 0 || py < 0) {
                    end_n = i;
                    break;
                }
                lm = luma[(size_t)py * width + (size_t)px];
                lo2 = (px + step_x >= 0 && px + step_x < w && py + step_y >= 0 && py + step_y < h)
                          ? luma[(size_t)(py + step_y) * width + (size_t)(px + step_x)]
                          : lm;
                dev_n = (lm + lo2 + 1) / 2 - local;
                if (4 * absi(dev_n) >= gradient) {
                    end_n = i;
                    break;
                }
            }
            for (i = 1; i <= kSearchSteps; ++i) {
                const int px = horizontal ? x + i : x, py = horizontal ? y : y + i;
                int lm, lo2;
                if (px >= w || py >= h) {
                    end_p = i;
                    break;
                }
                lm = luma[(size_t)py * width + (size_t)px];
                lo2 = (px + step_x >= 0 && px + step_x < w && py + step_y >= 0 && py + step_y < h)
                          ? luma[(size_t)(py + step_y) * width + (size_t)(px + step_x)]
                          : lm;
                dev_p = (lm + lo2 + 1) / 2 - local;
                if (4 * absi(dev_p) >= gradient) {
                    end_p = i;
                    break;
                }
            }
            {
                /* Distance to the nearer end: 0.5 at an end, 0 in the middle of a
                 * span; only where the pixel lies on the side of the edge that the
                 * step at that end leads to (else its neighbour is blended). */
                const int nearer = end_n < end_p ? end_n : end_p;
                const int dev = end_n < end_p ? dev_n : dev_p;
                const float span = (float)(end_n + end_p);
                blend = ((dev < 0) != (m < local)) ? 0.5f - (float)nearer / span : 0.0f;
                if (blend < 0.0f) blend = 0.0f;
            }
            {
                /* Sub-pixel: how far the pixel stands out of its 3 x 3 mean. */
                const float mean = (2.0f * (float)(n + s + e + wv) + (float)(nw + ne + sw + se)) / 12.0f;
                float t = (mean > (float)m ? mean - (float)m : (float)m - mean) / (float)range;
                if (t > 1.0f) t = 1.0f;
                t = t * t * (3.0f - 2.0f * t);
                subpixel = t * t * kSubpixel;
            }
            if (subpixel > blend) blend = subpixel;
            {
                const int ox = x + step_x, oy = y + step_y;
                const uint8_t* o = (ox >= 0 && ox < w && oy >= 0 && oy < h)
                                       ? src + ((size_t)oy * width + (size_t)ox) * 4u
                                       : c;
                int k;
                for (k = 0; k < 4; ++k)
                    out[4 * x + k] = (uint8_t)((float)c[k] + blend * (float)(o[k] - c[k]) + 0.5f);
            }
        }
    }
}
