// The volume readers on hostile headers (issue 14): sizes that overflow or
// that the file cannot hold are Error(Input) before any voxel is allocated;
// a valid but tiny volume fails the scan with an error, not std::terminate
// (the exception used to leave scan_volume's worker threads running).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "acquire/volume/read_volume.hpp"
#include "acquire/volume/read_volume_head.hpp"
#include "acquire/volume/scan_volume.hpp"
#include "acquire/volume/volume_formats.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

using namespace mimik;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) {
    fs::create_directories(MIMIK_TEST_TMP_DIR);
    return std::string(MIMIK_TEST_TMP_DIR) + "/" + name;
}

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

Volume small_volume(int n) {
    Volume v;
    v.nx = v.ny = v.nz = n;
    v.hu.assign(v.size(), -1000.f);
    return v;
}

std::string nrrd_header(const std::string& sizes, const std::string& encoding) {
    return "NRRD0004\ntype: short\ndimension: 3\nsizes: " + sizes + "\nencoding: " + encoding +
           "\nendian: little\n\n";
}

// A CT slice in explicit VR little endian, written element by element (GDCM's
// writer, behind write_dicom_series, writes implicit VR only), so that a test
// can give an element another value representation or length. 3 columns x 2
// rows of int16 values 1024 + 10 i + z, rescaled by -1024: HU 10 i + z.
struct ExplicitSlice {
    double z = 0;
    std::string rows_vr = "US";
    std::vector<uint8_t> rows_value = {2, 0};
    std::string photometric = "MONOCHROME2 ";
    std::vector<std::vector<uint8_t>> extra;  // whole elements, inserted first in the data set

    static void put(std::vector<uint8_t>& b, uint16_t g, uint16_t e, const std::string& vr, std::vector<uint8_t> v) {
        if (v.size() % 2) v.push_back(vr == "UI" ? 0 : ' ');
        const bool long_form = vr == "OB" || vr == "OW" || vr == "SQ" || vr == "UN" || vr == "UT";
        const uint8_t head[6] = {uint8_t(g), uint8_t(g >> 8), uint8_t(e), uint8_t(e >> 8), uint8_t(vr[0]), uint8_t(vr[1])};
        b.insert(b.end(), head, head + 6);
        const uint32_t n = uint32_t(v.size());
        if (long_form) {
            const uint8_t len[6] = {0, 0, uint8_t(n), uint8_t(n >> 8), uint8_t(n >> 16), uint8_t(n >> 24)};
            b.insert(b.end(), len, len + 6);
        } else {
            const uint8_t len[2] = {uint8_t(n), uint8_t(n >> 8)};
            b.insert(b.end(), len, len + 2);
        }
        b.insert(b.end(), v.begin(), v.end());
    }
    static std::vector<uint8_t> text(const std::string& s) { return {s.begin(), s.end()}; }
    static std::vector<uint8_t> us(uint16_t x) { return {uint8_t(x), uint8_t(x >> 8)}; }

    std::vector<uint8_t> bytes() const {
        std::vector<uint8_t> meta;
        put(meta, 0x0002, 0x0002, "UI", text("1.2.840.10008.5.1.4.1.1.2"));
        put(meta, 0x0002, 0x0010, "UI", text("1.2.840.10008.1.2.1"));
        std::vector<uint8_t> b(128, 0);
        b.insert(b.end(), {'D', 'I', 'C', 'M'});
        const uint32_t n = uint32_t(meta.size());
        put(b, 0x0002, 0x0000, "UL", {uint8_t(n), uint8_t(n >> 8), uint8_t(n >> 16), uint8_t(n >> 24)});
        b.insert(b.end(), meta.begin(), meta.end());
        for (const auto& e : extra) b.insert(b.end(), e.begin(), e.end());
        put(b, 0x0008, 0x0016, "UI", text("1.2.840.10008.5.1.4.1.1.2"));
        put(b, 0x0008, 0x0060, "CS", text("CT"));
        put(b, 0x0020, 0x000e, "UI", text("1.2.3.4"));
        char ipp[64];
        std::snprintf(ipp, sizeof ipp, "0\\0\\%g", z);
        put(b, 0x0020, 0x0032, "DS", text(ipp));
        put(b, 0x0020, 0x0037, "DS", text("1\\0\\0\\0\\1\\0"));
        put(b, 0x0028, 0x0002, "US", us(1));
        put(b, 0x0028, 0x0004, "CS", text(photometric));
        put(b, 0x0028, 0x0010, rows_vr, rows_value);
        put(b, 0x0028, 0x0011, "US", us(3));
        put(b, 0x0028, 0x0030, "DS", text("0.5\\0.5"));
        put(b, 0x0028, 0x0100, "US", us(16));
        put(b, 0x0028, 0x0101, "US", us(16));
        put(b, 0x0028, 0x0102, "US", us(15));
        put(b, 0x0028, 0x0103, "US", us(1));
        put(b, 0x0028, 0x1052, "DS", text("-1024"));
        put(b, 0x0028, 0x1053, "DS", text("1"));
        std::vector<uint8_t> px;
        for (int i = 0; i < 6; ++i) {
            const std::vector<uint8_t> v = us(uint16_t(1024 + 10 * i + int(z)));
            px.insert(px.end(), v.begin(), v.end());
        }
        put(b, 0x7fe0, 0x0010, "OW", px);
        return b;
    }
};

// Two explicit-VR slices at z = 0 and 2 mm in a fresh folder.
std::string explicit_series(const std::string& name, ExplicitSlice s) {
    const std::string dir = tmp(name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (double z : {0.0, 2.0}) {
        s.z = z;
        write_file_atomic(dir + "/slice_" + std::to_string(int(z)) + ".dcm", s.bytes());
    }
    return dir;
}

}  // namespace

TEST_CASE("NRRD: sizes the file cannot hold, or that overflow, are rejected from the header") {
    const std::string p = tmp("huge.nrrd");
    write_file_atomic(p, nrrd_header("100000 100000 100000", "raw") + std::string(16, '\0'));
    const std::string e = input_error([&] { read_volume(p); });
    CHECK(contains(e, p + ": sizes"));
    CHECK(contains(e, "100000 100000 100000"));

    // 2^40 along each axis: the product overflows 64 bits.
    const std::string q = tmp("overflow.nrrd");
    write_file_atomic(q, nrrd_header("1099511627776 1099511627776 1099511627776", "raw") + std::string(16, '\0'));
    CHECK(contains(input_error([&] { read_volume(q); }), q));

    // 4 x 4 x 4 shorts are 128 bytes; 127 are there.
    const std::string r = tmp("short.nrrd");
    write_file_atomic(r, nrrd_header("4 4 4", "raw") + std::string(127, '\0'));
    CHECK(contains(input_error([&] { read_volume(r); }), "has 127 bytes"));
    write_file_atomic(r, nrrd_header("4 4 4", "raw") + std::string(128, '\0'));
    CHECK(read_volume(r).size() == 64);

    // gzip: at most 1032 : 1, so 2^30 shorts need 2 MiB of compressed data.
    const std::string g = tmp("gzip.nrrd");
    write_file_atomic(g, nrrd_header("1024 1024 1024", "gzip") + std::string(100, '\0'));
    CHECK(contains(input_error([&] { read_volume(g); }), "gzip"));
}

TEST_CASE("NRRD: a header line longer than 512 bytes is refused before teem quotes it (stack overflow in biff)") {
    const std::string p = tmp("long_line.nrrd");
    std::string directions = "space directions:";
    for (int i = 0; i < 60; ++i) directions += " (1000,1000,1000)";
    write_file_atomic(p, "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\n" + directions +
                             "\nencoding: raw\n\n" + std::string(256, '\0'));
    const std::string e = input_error([&] { read_volume(p); });
    CHECK(contains(e, p));
    CHECK(contains(e, "header line 5"));
    CHECK(contains(e, "longer than 512 bytes"));
    // A long comment is fine: teem skips comments; the volume reads.
    const std::string q = tmp("long_comment.nrrd");
    write_file_atomic(q, "NRRD0004\n# " + std::string(2000, 'x') +
                             "\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: little\n\n" + std::string(256, '\0'));
    CHECK(read_nrrd(q).size() > 0);
}

TEST_CASE("NIfTI: dimensions beyond the file's bytes are rejected before loading") {
    const std::string p = tmp("small.nii");
    write_nifti(small_volume(4), p);
    std::vector<uint8_t> b = read_file(p);
    REQUIRE(b.size() > 348);
    // dim[1..3] are int16 at bytes 42, 44, 46 of the header.
    const int16_t big = 30000;
    for (int k = 0; k < 3; ++k) std::memcpy(&b[size_t(42 + 2 * k)], &big, 2);
    const std::string q = tmp("huge.nii");
    write_file_atomic(q, b);
    const std::string e = input_error([&] { read_volume(q); });
    CHECK(contains(e, q + ": dim"));
    CHECK(contains(e, "30000 x 30000 x 30000"));
    // A fourth dimension of 32767 frames is no 3D scalar volume.
    b = read_file(p);
    const int16_t four = 4, frames = 32767;
    std::memcpy(&b[40], &four, 2);
    std::memcpy(&b[48], &frames, 2);
    write_file_atomic(q, b);
    CHECK(contains(input_error([&] { read_volume(q); }), "3D scalar volume"));
}

TEST_CASE("DICOM: Rows x Columns beyond the file's pixel data are rejected") {
    const std::string dir = tmp("dicom_bad");
    fs::remove_all(dir);
    write_dicom_series(small_volume(4), dir);
    // (0028,0010) Rows: the value is 8 bytes after the tag in explicit and implicit VR.
    const std::string slice = dir + "/slice_0001.dcm";
    std::vector<uint8_t> b = read_file(slice);
    const uint8_t tag[4] = {0x28, 0x00, 0x10, 0x00};
    size_t at = 0;
    for (size_t i = 132; i + 10 < b.size() && !at; ++i)
        if (std::memcmp(&b[i], tag, 4) == 0) at = i;
    REQUIRE(at > 0);
    const uint16_t rows = 60000;
    std::memcpy(&b[at + 8], &rows, 2);
    write_file_atomic(slice, b);
    const std::string e = input_error([&] { read_volume(dir); });
    CHECK(contains(e, "slice_0001.dcm"));
}

TEST_CASE("a valid 2 x 2 x 2 NRRD is an error of the scan, not an abort") {
    const std::string p = tmp("tiny.nrrd");
    write_nrrd(small_volume(2), p);
    const VolumeHead head = read_volume_head(p);
    CHECK_THROWS_AS(scan_volume(head, VolumeScanOptions{}, silent_progress()), Error);
}

TEST_CASE("every seed of the fuzz corpus is a valid volume for its reader (DICOM: one slice)") {
    int n = 0;
    for (const auto& e : fs::directory_iterator(MIMIK_VOLUME_FUZZ_CORPUS)) {
        CAPTURE(e.path().string());
        if (e.path().filename().string().rfind("regression_", 0) == 0) continue;  // past findings, not seeds
        const std::vector<uint8_t> b = read_file(e.path().string());
        REQUIRE(b.size() > 1);
        const std::vector<uint8_t> file(b.begin() + 1, b.end());
        if (b[0] == 0) {
            write_file_atomic(tmp("seed.nrrd"), file);
            CHECK(read_nrrd(tmp("seed.nrrd")).size() > 0);
        } else if (b[0] == 1) {
            write_file_atomic(tmp("seed.nii"), file);
            CHECK(read_nifti(tmp("seed.nii")).size() == 64);
        } else {
            fs::remove_all(tmp("seed_dicom"));
            fs::create_directories(tmp("seed_dicom"));
            write_file_atomic(tmp("seed_dicom/a.dcm"), file);
            // One slice reaches the series check, the last one before the volume.
            CHECK(input_error([&] { read_dicom_series(tmp("seed_dicom")); }).find("at least 2 slices") != std::string::npos);
        }
        ++n;
    }
    CHECK(n >= 6);
}

TEST_CASE("DICOM: the volume fuzzer's findings are input errors or skipped files, never an abort in GDCM") {
    // GDCM allocates every declared value length (3 GB for a 1 kB file), and
    // aborts on meta elements it cannot read (a sequence, an unknown value
    // representation, a meta group the file ends inside).
    for (const char* name : {"huge_value_length", "meta_bad_vr", "meta_truncated", "meta_sequence",
                             "samples_per_pixel"}) {
        CAPTURE(name);
        const std::vector<uint8_t> b =
            read_file(std::string(MIMIK_VOLUME_FUZZ_CORPUS) + "/regression_dicom_" + name + ".bin");
        const std::string dir = tmp(std::string("dicom_") + name);
        fs::remove_all(dir);
        fs::create_directories(dir);
        write_file_atomic(dir + "/a.dcm", std::vector<uint8_t>(b.begin() + 1, b.end()));
        CHECK(contains(input_error([&] { read_dicom_series(dir); }), dir + "/a.dcm"));
    }
    // Findings that are no longer errors but files GDCM finds no image in:
    // recognition_code: a RecognitionCode (0008,0010) of 2 bytes 04 00 (the
    //   fuzzer turned Rows (0028,0010) into it; CI, main b3eec57). GDCM
    //   asserted on it; it is left out now, GDCM finds no Rows.
    // no_kept_element, meta_then_junk: no element of a CT slice after the meta
    //   group (GDCM asserted on a file that ended with it): skipped.
    for (const char* name : {"recognition_code", "no_kept_element", "meta_then_junk"}) {
        CAPTURE(name);
        const std::vector<uint8_t> b =
            read_file(std::string(MIMIK_VOLUME_FUZZ_CORPUS) + "/regression_dicom_" + name + ".bin");
        const std::string dir = tmp(std::string("dicom_") + name);
        fs::remove_all(dir);
        fs::create_directories(dir);
        write_file_atomic(dir + "/a.dcm", std::vector<uint8_t>(b.begin() + 1, b.end()));
        CHECK(contains(input_error([&] { read_dicom_series(dir); }), "no readable DICOM image"));
    }
}

TEST_CASE("DICOM: the length walk's rules one by one, on a valid slice") {
    const std::string dir = tmp("dicom_rules");
    fs::remove_all(dir);
    write_dicom_series(small_volume(4), dir);
    const std::vector<uint8_t> good = read_file(dir + "/slice_0000.dcm");
    for (int k = 1; k < 4; ++k) fs::remove(dir + "/slice_000" + std::to_string(k) + ".dcm");
    auto with = [&](const std::function<void(std::vector<uint8_t>&)>& edit) {
        std::vector<uint8_t> b = good;
        edit(b);
        write_file_atomic(dir + "/slice_0000.dcm", b);
        return input_error([&] { read_dicom_series(dir); });
    };
    // Unchanged, one slice: the series check.
    CHECK(contains(with([](std::vector<uint8_t>&) {}), "at least 2 slices"));
    // The first meta element after the group length gets VR "ZZ".
    CHECK(contains(with([](std::vector<uint8_t>& b) { b[144 + 4] = 'Z'; b[144 + 5] = 'Z'; }),
                   "invalid value representation"));
    // Cut in the middle of the pixel data.
    CHECK(contains(with([](std::vector<uint8_t>& b) { b.resize(b.size() - 3); }), "left"));
    // Cut inside the meta group.
    CHECK(contains(with([](std::vector<uint8_t>& b) { b.resize(150); }), "slice_0000.dcm"));
    // No "DICM": not DICOM, skipped, so the folder has no image.
    CHECK(contains(with([](std::vector<uint8_t>& b) { b[128] = 'X'; }), "no readable DICOM image"));
    // The pixel data (implicit VR: a native transfer syntax) given an undefined
    // length, as if it held fragments (the volume fuzzer's finding: GDCM asserts).
    CHECK(contains(with([](std::vector<uint8_t>& b) {
                       const uint8_t tag[4] = {0xe0, 0x7f, 0x10, 0x00};
                       const auto it = std::find_end(b.begin(), b.end(), tag, tag + 4);
                       REQUIRE(it != b.end());
                       std::fill(it + 4, it + 8, uint8_t(0xff));
                   }),
                   "pixel data of undefined length in a native"));
}

TEST_CASE("DICOM: an explicit VR little endian series reads, elements a CT does not need never reach GDCM") {
    ExplicitSlice plain;
    const Volume v = read_dicom_series(explicit_series("dicom_explicit", plain));
    CHECK(v.nx == 3);
    CHECK(v.ny == 2);
    CHECK(v.nz == 2);
    CHECK(v.spacing_mm.isApprox(Eigen::Vector3d(0.5, 0.5, 2)));
    CHECK(v.orientation_from == "DICOM ImageOrientationPatient");
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 6; ++i) CHECK(v.hu[size_t(k) * 6 + i] == float(10 * i + 2 * k));
    // The volume fuzzer's finding (CI, main b3eec57): a RecognitionCode
    // (0008,0010) other than "ACR-NEMA", "ACRNEMA" or "MIPS 2.0" made GDCM
    // abort (an assert in PixmapReader::ReadImageInternal). With it, a private
    // element and palette data a MONOCHROME2 slice ignores: the same volume.
    ExplicitSlice odd = plain;
    std::vector<uint8_t> e;
    ExplicitSlice::put(e, 0x0008, 0x0010, "SH", ExplicitSlice::text("XY"));
    odd.extra.push_back(e);
    e.clear();
    ExplicitSlice::put(e, 0x0009, 0x0010, "LO", ExplicitSlice::text("SOME VENDOR"));
    odd.extra.push_back(e);
    e.clear();
    ExplicitSlice::put(e, 0x0028, 0x1201, "OW", {1, 2, 3, 4});
    odd.extra.push_back(e);
    const Volume w = read_dicom_series(explicit_series("dicom_explicit_odd", odd));
    CHECK(w.hu == v.hu);
    CHECK(w.spacing_mm == v.spacing_mm);
    CHECK(w.origin_mm == v.origin_mm);
}

TEST_CASE("DICOM: an element GDCM reads with another value representation or length is an input error") {
    // GDCM asserts when an element it reads has a VR other than the dictionary's.
    ExplicitSlice s;
    s.rows_vr = "SS";
    std::string m = input_error([&] { read_dicom_series(explicit_series("dicom_rows_vr", s)); });
    CHECK(contains(m, "slice_0.dcm: Rows (0028,0010): expected value representation US (got SS)"));
    s = ExplicitSlice();
    s.rows_value = {2, 0, 2, 0};
    m = input_error([&] { read_dicom_series(explicit_series("dicom_rows_length", s)); });
    CHECK(contains(m, "Rows (0028,0010): expected one US value (2 bytes) (got 4 bytes)"));
    // A palette needs the colour tables, which are left out.
    s = ExplicitSlice();
    s.photometric = "PALETTE COLOR ";
    m = input_error([&] { read_dicom_series(explicit_series("dicom_palette", s)); });
    CHECK(contains(m, "PhotometricInterpretation: expected a greyscale CT slice (MONOCHROME1 or MONOCHROME2) (got PALETTE COLOR)"));
}
