// DICOM CT series through GDCM.
#include "acquire/volume/volume_formats.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <gdcmAttribute.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmUIDGenerator.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <unistd.h>
#include <vector>

namespace mimik {

namespace {

struct Slice {
    std::string file;
    Eigen::Vector3d position;  // image position (patient), mm
    double along = 0;          // position along the slice normal, mm
    std::vector<float> hu;
};

std::string series_uid(const gdcm::DataSet& ds) {
    const gdcm::Tag tag(0x0020, 0x000e);
    if (!ds.FindDataElement(tag)) return {};
    const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
    if (!bv) return {};
    std::string s(bv->GetPointer(), bv->GetLength());
    while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
    return s;
}

template <typename T>
void to_hu(const std::vector<char>& buf, double slope, double inter, std::vector<float>& out) {
    const size_t n = buf.size() / sizeof(T);
    out.resize(n);
    for (size_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, buf.data() + i * sizeof(T), sizeof(T));
        out[i] = float(double(v) * slope + inter);
    }
}

// The top-level data elements a greyscale CT slice needs, with the value
// representation DICOM's data dictionary gives them (PS3.6). Only these reach
// GDCM (see screen_dicom).
struct KeptElement {
    uint16_t group, element;
    const char* name;
    const char* vr;  // "OX": OB or OW (pixel data)
};
constexpr KeptElement kKept[] = {
    {0x0008, 0x0016, "SOPClassUID", "UI"},          // the media storage when the meta group has none
    {0x0008, 0x0060, "Modality", "CS"},             // the media storage, by GDCM's heuristics
    {0x0018, 0x1164, "ImagerPixelSpacing", "DS"},   // the pixel spacing of projection images
    {0x0018, 0x2010, "NominalScannedPixelSpacing", "DS"},  // ... and of secondary capture
    {0x0020, 0x000e, "SeriesInstanceUID", "UI"},
    {0x0020, 0x0032, "ImagePositionPatient", "DS"},
    {0x0020, 0x0037, "ImageOrientationPatient", "DS"},
    {0x0028, 0x0002, "SamplesPerPixel", "US"},
    {0x0028, 0x0004, "PhotometricInterpretation", "CS"},
    {0x0028, 0x0006, "PlanarConfiguration", "US"},
    {0x0028, 0x0008, "NumberOfFrames", "IS"},
    {0x0028, 0x0010, "Rows", "US"},
    {0x0028, 0x0011, "Columns", "US"},
    {0x0028, 0x0030, "PixelSpacing", "DS"},
    {0x0028, 0x0100, "BitsAllocated", "US"},
    {0x0028, 0x0101, "BitsStored", "US"},
    {0x0028, 0x0102, "HighBit", "US"},
    {0x0028, 0x0103, "PixelRepresentation", "US"},
    {0x0028, 0x1052, "RescaleIntercept", "DS"},
    {0x0028, 0x1053, "RescaleSlope", "DS"},
    {0x0028, 0x1054, "RescaleType", "LO"},
    {0x7fe0, 0x0010, "PixelData", "OX"},
};

// GDCM (Debian's build keeps its asserts) aborts the process on many odd
// files, and allocates every data element's declared value length before it
// reads the value (a 1 kB file declaring a 3 GB element makes it allocate
// 3 GB). This walk checks the file first and returns in *gdcm_bytes what GDCM
// may see:
// - every declared length against the bytes left in the file (sequences and
//   items of undefined length are walked into, not over);
// - the file meta group: explicit VR, plain values, not cut short, not the
//   deflated transfer syntax (its lengths cannot be checked before inflating);
// - every explicit value representation is one of DICOM's;
// - the data set keeps only the first occurrence of each element of kKept,
//   each with its dictionary VR (explicit files), a plain value of defined
//   length (pixel data: also fragments), one 2-byte value for US; everything
//   else (private groups, overlays, curves, icon images, palette tables, the
//   ACR-NEMA recognition code, ...: GDCM asserts on malformed ones, and a CT
//   volume needs none of them) is left out, bytes as they are;
// - the pixel format a CT slice has: one sample, MONOCHROME1 or 2, 8, 12, 16
//   or 32 bits allocated, bits stored and the high bit within them, pixel
//   representation 0 or 1.
// Returns false for a file that is not DICOM Part 10 ("DICM" at offset 128)
// or has no pixel data: such files are skipped like other non-DICOM files. Throws Error(Input) for a
// file that breaks a rule above.
bool screen_dicom(const std::vector<uint8_t>& b, const std::string& file, std::string* gdcm_bytes) {
    if (b.size() < 132 || std::memcmp(&b[128], "DICM", 4) != 0) return false;
    auto u16 = [&](size_t at, bool big) {
        return big ? uint32_t(b[at] << 8 | b[at + 1]) : uint32_t(b[at] | b[at + 1] << 8);
    };
    auto u32 = [&](size_t at, bool big) {
        return big ? (uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 | uint32_t(b[at + 2]) << 8 | b[at + 3])
                   : (uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24);
    };
    auto where = [](uint32_t group, uint32_t element) {
        char t[16];
        std::snprintf(t, sizeof t, "(%04x,%04x)", group, element);
        return std::string(t);
    };
    auto truncated = [&](size_t at) { fail_input(file, "", "truncated data element at byte " + std::to_string(at)); };
    // Open containers of undefined length, closed by a sequence delimiter:
    // elements (a sequence; implicit VR inside a UN one) or pixel data fragments.
    enum class Ctx { Elements, ImplicitElements, Fragments };
    std::vector<Ctx> open;
    std::vector<size_t> ends;  // ends of the open containers of defined length
    // The data set's top-level elements, in file order; each one's bytes run
    // to the next one's start.
    struct TopElement {
        uint32_t group, element;
        size_t start, value = 0;
        uint64_t length = 0;
        std::string vr;  // explicit VR files
        bool plain = false;  // a value of defined length (not a sequence, not fragments)
    };
    std::vector<TopElement> top;
    std::string syntax;
    std::pair<size_t, uint64_t> meta_length{0, 0};  // where the meta group's elements start, their declared length
    size_t at = 132;
    bool meta = true, explicit_vr = true, big = false, native = false;
    while (at < b.size()) {
        while (!ends.empty() && at >= ends.back()) ends.pop_back();
        if (at + 8 > b.size()) truncated(at);
        const bool be = big && !meta;
        const uint32_t group = u16(at, be), element = u16(at + 2, be);
        if (meta && group != 0x0002) {
            // End of the file meta group: the rest is encoded as its transfer syntax says.
            meta = false;
            while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
            if (syntax == "1.2.840.10008.1.2.1.99")
                fail_input(file, "TransferSyntaxUID", "the deflated transfer syntax is not supported", syntax);
            explicit_vr = syntax != "1.2.840.10008.1.2";
            big = syntax == "1.2.840.10008.1.2.2";
            native = !explicit_vr || syntax == "1.2.840.10008.1.2.1" || big;
            continue;
        }
        TopElement* t = nullptr;
        if (!meta && open.empty() && ends.empty()) {
            top.push_back(TopElement{group, element, at, 0, 0, std::string(), false});
            t = &top.back();
        }
        const Ctx ctx = open.empty() ? Ctx::Elements : open.back();
        uint64_t length;
        if (group == 0xfffe) {  // item (E000), item delimiter (E00D), sequence delimiter (E0DD)
            length = u32(at + 4, be);
            at += 8;
            if (element == 0xe0dd) {
                if (!open.empty()) open.pop_back();
                continue;
            }
            if (element == 0xe000 && ctx != Ctx::Fragments) {  // an item of a sequence holds elements
                if (length != 0xffffffffu) {
                    if (length > b.size() - at) truncated(at);
                    ends.push_back(at + size_t(length));
                }
                continue;
            }
            if (element != 0xe000 || length == 0xffffffffu) continue;
        } else {
            bool container = false;
            Ctx inner = Ctx::Elements;
            std::string vr;
            if ((explicit_vr || meta) && ctx != Ctx::ImplicitElements) {
                vr = {char(b[at + 4]), char(b[at + 5])};
                // GDCM asserts (aborts) on an explicit element whose VR it does not know.
                static const char* kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO",
                                             "LT", "OB", "OD", "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ",
                                             "SS", "ST", "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
                bool known = false;
                for (const char* v : kVrs) known = known || vr == v;
                if (!known)
                    fail_input(file, where(group, element), "invalid value representation at byte " + std::to_string(at),
                               std::to_string(b[at + 4]) + " " + std::to_string(b[at + 5]));
                static const char* kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
                bool long_form = false;
                for (const char* l : kLong) long_form = long_form || vr == l;
                if (long_form) {
                    if (at + 12 > b.size()) truncated(at);
                    length = u32(at + 8, be);
                    at += 12;
                } else {
                    length = u16(at + 6, be);
                    at += 8;
                }
                const bool sq = vr == "SQ", un = vr == "UN";
                // GDCM asserts on a sequence or an undefined length in the meta group.
                if (meta && (sq || length == 0xffffffffu))
                    fail_input(file, where(group, element), "a file meta element must be a plain value",
                               vr + (length == 0xffffffffu ? ", undefined length" : ""));
                container = sq;
                if (length == 0xffffffffu)
                    inner = sq ? Ctx::Elements : un ? Ctx::ImplicitElements : Ctx::Fragments;
            } else {
                length = u32(at + 4, be);
                at += 8;
                inner = ctx == Ctx::ImplicitElements ? Ctx::ImplicitElements : Ctx::Elements;
            }
            // Fragments (an undefined length) belong to the encapsulated
            // (compressed) transfer syntaxes; in a native one GDCM asserts on them.
            if (!meta && native && group == 0x7fe0 && element == 0x0010 && length == 0xffffffffu)
                fail_input(file, "PixelData " + where(group, element),
                           "pixel data of undefined length in a native (uncompressed) transfer syntax", syntax);
            if (t) {
                t->vr = vr;
                t->value = at;
                t->length = length;
                t->plain = !container && length != 0xffffffffu;
            }
            if (meta && group == 0x0002 && element == 0x0010 && length <= b.size() - at)
                syntax.assign(reinterpret_cast<const char*>(&b[at]), size_t(length));
            if (meta && group == 0x0002 && element == 0x0000 && length == 4 && at + 4 <= b.size())
                meta_length = {at + 4, u32(at, false)};
            if (length == 0xffffffffu) {
                open.push_back(inner);
                continue;
            }
            if (length > b.size() - at)
                fail_input(file, where(group, element),
                           "data element declares " + std::to_string(length) + " bytes but the file has " +
                               std::to_string(b.size() - at) + " left");
            if (container) {  // a sequence of defined length: its items follow inline
                ends.push_back(at + size_t(length));
                continue;
            }
        }
        // A value or a pixel data fragment of defined length: skip it.
        if (length > b.size() - at)
            fail_input(file, "", "item declares " + std::to_string(length) + " bytes but the file has " +
                                     std::to_string(b.size() - at) + " left");
        at += size_t(length);
    }
    if (meta) fail_input(file, "", "the file ends inside the file meta information (no data set)");

    // The kept elements, checked; GDCM reads them without looking (it asserts
    // on a VR other than the dictionary's, on a US that is not 2 bytes, ...).
    const size_t meta_end = top.empty() ? b.size() : top.front().start;
    gdcm_bytes->assign(reinterpret_cast<const char*>(b.data()), meta_end);
    std::map<uint32_t, const TopElement*> kept;  // (group << 16 | element) -> first occurrence
    for (size_t i = 0; i < top.size(); ++i) {
        const TopElement& e = top[i];
        const KeptElement* k = nullptr;
        for (const KeptElement& c : kKept)
            if (c.group == e.group && c.element == e.element) k = &c;
        if (!k || !kept.emplace(e.group << 16 | e.element, &e).second) continue;
        const std::string field = std::string(k->name) + " " + where(e.group, e.element);
        const bool pixels = std::strcmp(k->vr, "OX") == 0;
        if (!e.vr.empty() && (pixels ? e.vr != "OB" && e.vr != "OW" : e.vr != k->vr))
            fail_input(file, field, std::string("expected value representation ") + (pixels ? "OB or OW" : k->vr), e.vr);
        if (!e.plain && !pixels) fail_input(file, field, "expected a plain value (not a sequence, a defined length)");
        if (std::strcmp(k->vr, "US") == 0 && e.length != 0 && e.length != 2)
            fail_input(file, field, "expected one US value (2 bytes)", std::to_string(e.length) + " bytes");
        const size_t end = i + 1 < top.size() ? top[i + 1].start : b.size();
        gdcm_bytes->append(reinterpret_cast<const char*>(b.data()) + e.start, end - e.start);
    }
    // GDCM reads the meta group by its declared length and asserts when the data ends first.
    if (meta_length.first && meta_length.second > gdcm_bytes->size() - meta_length.first)
        fail_input(file, "FileMetaInformationGroupLength", "the file meta information is longer than the file",
                   std::to_string(meta_length.second));
    // No pixel data: not an image (a report, a DICOMDIR), skipped. (GDCM would
    // also assert on a file that ends with its meta group.)
    if (!kept.count(0x7fe0u << 16 | 0x0010)) return false;
    const bool be = big;
    auto us = [&](uint32_t element, uint32_t fallback) {
        const auto it = kept.find(0x0028u << 16 | element);
        return it == kept.end() || it->second->length != 2 ? fallback : u16(it->second->value, be);
    };
    auto text = [&](uint32_t element) {
        const auto it = kept.find(0x0028u << 16 | element);
        if (it == kept.end()) return std::string();
        std::string s(reinterpret_cast<const char*>(&b[it->second->value]), size_t(it->second->length));
        while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
        return s.substr(std::min(s.size(), s.find_first_not_of(' ')));
    };
    const uint32_t samples = us(0x0002, 1), allocated = us(0x0100, 16), stored = us(0x0101, allocated),
                   high = us(0x0102, stored - 1), representation = us(0x0103, 0);
    const std::string photometric = text(0x0004);
    if (samples != 1) fail_input(file, "SamplesPerPixel", "expected a greyscale CT slice (1 sample per pixel)", std::to_string(samples));
    // Empty: GDCM takes MONOCHROME2 for one sample. A palette would need its
    // tables, left out above (GDCM aborts when they are missing).
    if (!photometric.empty() && photometric != "MONOCHROME1" && photometric != "MONOCHROME2")
        fail_input(file, "PhotometricInterpretation", "expected a greyscale CT slice (MONOCHROME1 or MONOCHROME2)",
                   photometric);
    if (allocated != 8 && allocated != 12 && allocated != 16 && allocated != 32)
        fail_input(file, "BitsAllocated", "expected 8, 12, 16 or 32", std::to_string(allocated));
    if (stored < 1 || stored > allocated) fail_input(file, "BitsStored", "must be in 1 .. BitsAllocated", std::to_string(stored));
    if (high >= allocated) fail_input(file, "HighBit", "must be below BitsAllocated", std::to_string(high));
    if (representation > 1) fail_input(file, "PixelRepresentation", "must be 0 or 1", std::to_string(representation));
    return true;
}

}  // namespace

Volume read_dicom_series(const std::string& dir) {
    namespace fs = std::filesystem;
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file()) files.push_back(e.path().string());
    if (ec) fail_input(dir, "", "cannot list the DICOM folder: " + ec.message());
    std::sort(files.begin(), files.end());
    std::map<std::string, std::vector<Slice>> series;
    int cols = -1, rows = -1;
    uint64_t total_voxels = 0;
    Eigen::Vector3d row_dir, col_dir;
    Eigen::Vector2d pixel(1, 1);
    std::string orientation_from;
    for (const std::string& f : files) {
        const std::vector<uint8_t> bytes = read_file(f);
        std::string screened;
        if (!screen_dicom(bytes, f, &screened)) continue;  // not DICOM Part 10 (a README, ...): skipped
        std::istringstream stream(std::move(screened));
        gdcm::ImageReader reader;
        reader.SetStream(stream);
        if (!reader.Read()) continue;  // not an image (a DICOMDIR, a report): skipped
        const gdcm::Image& im = reader.GetImage();
        if (im.GetNumberOfDimensions() != 2 && !(im.GetNumberOfDimensions() == 3 && im.GetDimension(2) == 1))
            fail_input(f, "NumberOfFrames", "multi-frame images are not supported",
                       std::to_string(im.GetDimension(2)));
        if (im.GetPixelFormat().GetSamplesPerPixel() != 1)
            fail_input(f, "SamplesPerPixel", "expected a greyscale CT slice",
                       std::to_string(im.GetPixelFormat().GetSamplesPerPixel()));
        const int c = int(im.GetDimension(0)), r = int(im.GetDimension(1));
        const double* dc = im.GetDirectionCosines();
        const double* org = im.GetOrigin();
        const double* sp = im.GetSpacing();
        Slice s;
        s.file = f;
        s.position = Eigen::Vector3d(org[0], org[1], org[2]);
        if (cols < 0) {
            if (reader.GetFile().GetDataSet().FindDataElement(gdcm::Tag(0x0020, 0x0037)))
                orientation_from = "DICOM ImageOrientationPatient";
            cols = c;
            rows = r;
            row_dir = Eigen::Vector3d(dc[0], dc[1], dc[2]);
            col_dir = Eigen::Vector3d(dc[3], dc[4], dc[5]);
            pixel = Eigen::Vector2d(sp[0], sp[1]);
        } else if (c != cols || r != rows) {
            fail_input(f, "Rows/Columns", "slice size differs from the rest of the series",
                       std::to_string(c) + " x " + std::to_string(r) + " vs " + std::to_string(cols) + " x " +
                           std::to_string(rows));
        }
        // The pixel buffer GDCM would allocate follows from Rows x Columns in the
        // header: check it against the file (uncompressed pixel data is in the
        // file; a compressed transfer syntax is bounded by deflate's ratio, a
        // generous bound for RLE and lossless JPEG) and the volume limit.
        const uint64_t slice_voxels = uint64_t(im.GetDimension(0)) * uint64_t(im.GetDimension(1));
        const uint64_t file_bytes = uint64_t(bytes.size());
        if (slice_voxels == 0 || slice_voxels > kMaxVolumeVoxels ||
            uint64_t(im.GetBufferLength()) > file_bytes * kMaxDeflateRatio ||
            (!im.GetTransferSyntax().IsEncapsulated() && !im.GetTransferSyntax().IsEncoded() &&
             uint64_t(im.GetBufferLength()) > file_bytes))
            fail_input(f, "Rows/Columns", "the header declares more pixel data than the file holds",
                       std::to_string(im.GetDimension(0)) + " x " + std::to_string(im.GetDimension(1)));
        total_voxels += slice_voxels;
        if (total_voxels > kMaxVolumeVoxels)
            fail_input(dir, "", "the series has more than 2^30 voxels", std::to_string(total_voxels));
        std::vector<char> buf(im.GetBufferLength());
        if (!im.GetBuffer(buf.data())) fail_input(f, "PixelData", "cannot decode the pixel data");
        const double slope = im.GetSlope(), inter = im.GetIntercept();
        const gdcm::PixelFormat pf = im.GetPixelFormat();
        switch (pf.GetScalarType()) {
            case gdcm::PixelFormat::INT16: to_hu<int16_t>(buf, slope, inter, s.hu); break;
            case gdcm::PixelFormat::UINT16: to_hu<uint16_t>(buf, slope, inter, s.hu); break;
            case gdcm::PixelFormat::INT8: to_hu<int8_t>(buf, slope, inter, s.hu); break;
            case gdcm::PixelFormat::UINT8: to_hu<uint8_t>(buf, slope, inter, s.hu); break;
            case gdcm::PixelFormat::INT32: to_hu<int32_t>(buf, slope, inter, s.hu); break;
            case gdcm::PixelFormat::UINT32: to_hu<uint32_t>(buf, slope, inter, s.hu); break;
            default: fail_input(f, "BitsAllocated", "unsupported pixel type", pf.GetScalarTypeAsString());
        }
        if (s.hu.size() != size_t(c) * r) fail_input(f, "PixelData", "pixel count does not match Rows x Columns");
        series[series_uid(reader.GetFile().GetDataSet())].push_back(std::move(s));
    }
    if (series.empty()) fail_input(dir, "", "no readable DICOM image in the folder");
    // The series with most slices (a folder may also hold a scout or a dose report).
    auto best = std::max_element(series.begin(), series.end(),
                                 [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
    std::vector<Slice>& slices = best->second;
    if (slices.size() < 2)
        fail_input(dir, "series " + best->first, "a volume needs at least 2 slices", std::to_string(slices.size()));
    const Eigen::Vector3d normal = row_dir.cross(col_dir).normalized();
    for (Slice& s : slices) s.along = s.position.dot(normal);
    std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });
    std::vector<double> gaps;
    for (size_t i = 1; i < slices.size(); ++i) gaps.push_back(slices[i].along - slices[i - 1].along);
    std::vector<double> sorted = gaps;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double dz = sorted[sorted.size() / 2];
    if (!(dz > 1e-3))
        fail_input(dir, "ImagePositionPatient", "slices share one position (duplicate series?)",
                   slices[0].file);
    for (size_t i = 0; i < gaps.size(); ++i)
        if (std::abs(gaps[i] - dz) > 0.05 * dz + 0.01) {
            std::ostringstream m;
            m << "slice spacing is not uniform between slices " << i << " and " << i + 1 << " (" << gaps[i]
              << " mm vs " << dz << " mm): missing or extra slices";
            fail_input(slices[i + 1].file, "ImagePositionPatient", m.str());
        }
    Volume v;
    v.source = dir;
    v.nx = cols;
    v.ny = rows;
    v.nz = int(slices.size());
    v.spacing_mm = Eigen::Vector3d(pixel[0], pixel[1], dz);
    v.direction.col(0) = row_dir.normalized();
    v.direction.col(1) = col_dir.normalized();
    v.direction.col(2) = normal;
    v.origin_mm = slices[0].position;
    v.orientation_from = orientation_from;
    v.hu.resize(v.size());
    for (int k = 0; k < v.nz; ++k)
        std::copy(slices[k].hu.begin(), slices[k].hu.end(), v.hu.begin() + size_t(k) * cols * rows);
    v.validate();
    return v;
}

void write_dicom_series(const Volume& volume, const std::string& dir) {
    namespace fs = std::filesystem;
    volume.validate();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(ErrorKind::Io, dir + ": cannot create the folder: " + ec.message());
    gdcm::UIDGenerator uid;
    const std::string study = uid.Generate();
    const std::string series = uid.Generate();
    const std::string frame = uid.Generate();
    const Eigen::Vector3d row_dir = volume.direction.col(0), col_dir = volume.direction.col(1);
    for (int k = 0; k < volume.nz; ++k) {
        gdcm::ImageWriter w;
        gdcm::Image& im = w.GetImage();
        // The origin is set while the image is 3D: GDCM keeps only NumberOfDimensions origin values.
        im.SetNumberOfDimensions(3);
        const Eigen::Vector3d ipp = volume.index_to_patient(Eigen::Vector3d(0, 0, k));
        const double org[3] = {ipp.x(), ipp.y(), ipp.z()};
        im.SetOrigin(org);
        im.SetNumberOfDimensions(2);
        im.SetDimension(0, unsigned(volume.nx));
        im.SetDimension(1, unsigned(volume.ny));
        im.SetSpacing(0, volume.spacing_mm[0]);
        im.SetSpacing(1, volume.spacing_mm[1]);
        im.SetSpacing(2, volume.spacing_mm[2]);
        const double dc[6] = {row_dir.x(), row_dir.y(), row_dir.z(), col_dir.x(), col_dir.y(), col_dir.z()};
        im.SetDirectionCosines(dc);
        im.SetPixelFormat(gdcm::PixelFormat(gdcm::PixelFormat::INT16));
        im.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
        im.SetIntercept(0);
        im.SetSlope(1);
        std::vector<int16_t> px(size_t(volume.nx) * volume.ny);
        for (size_t i = 0; i < px.size(); ++i)
            px[i] = int16_t(std::lround(std::clamp(volume.hu[size_t(k) * px.size() + i], -1024.f, 3071.f)));
        gdcm::DataElement pixeldata(gdcm::Tag(0x7fe0, 0x0010));
        pixeldata.SetByteValue(reinterpret_cast<const char*>(px.data()), uint32_t(px.size() * sizeof(int16_t)));
        im.SetDataElement(pixeldata);
        gdcm::DataSet& ds = w.GetFile().GetDataSet();
        auto put = [&](uint16_t g, uint16_t e, const std::string& value) {
            gdcm::DataElement de(gdcm::Tag(g, e));
            std::string v = value;
            const bool uid = (g == 0x0020 && (e == 0x000d || e == 0x000e || e == 0x0052)) || (g == 0x0008 && e == 0x0016);
            if (v.size() % 2) v.push_back(uid ? '\0' : ' ');
            de.SetByteValue(v.data(), uint32_t(v.size()));
            ds.Replace(de);
        };
        put(0x0008, 0x0016, "1.2.840.10008.5.1.4.1.1.2");  // CT Image Storage
        put(0x0008, 0x0060, "CT");
        put(0x0010, 0x0010, "MIMIK^PHANTOM");
        put(0x0020, 0x000d, study);
        put(0x0020, 0x000e, series);
        put(0x0020, 0x0052, frame);
        put(0x0020, 0x0013, std::to_string(k + 1));
        auto ds_list = [](std::initializer_list<double> values) {
            std::ostringstream s;
            s.precision(10);
            bool first = true;
            for (double x : values) {
                if (!first) s << '\\';
                s << x;
                first = false;
            }
            return s.str();
        };
        put(0x0018, 0x0050, ds_list({volume.spacing_mm[2]}));
        put(0x0020, 0x0032, ds_list({ipp.x(), ipp.y(), ipp.z()}));
        put(0x0020, 0x0037, ds_list({row_dir.x(), row_dir.y(), row_dir.z(), col_dir.x(), col_dir.y(), col_dir.z()}));
        put(0x0028, 0x0030, ds_list({volume.spacing_mm[1], volume.spacing_mm[0]}));  // row spacing, column spacing
        char name[32];
        std::snprintf(name, sizeof name, "slice_%04d.dcm", k);
        const std::string path = (fs::path(dir) / name).string();
        const std::string tmp = path + ".tmp-" + std::to_string(getpid());
        w.SetFileName(tmp.c_str());
        if (!w.Write()) {
            std::remove(tmp.c_str());
            throw Error(ErrorKind::Io, path + ": cannot write the DICOM slice");
        }
        if (std::rename(tmp.c_str(), path.c_str()) != 0) {
            std::remove(tmp.c_str());
            throw Error(ErrorKind::Io, path + ": cannot rename the temporary DICOM file");
        }
    }
}

}  // namespace mimik
