// NRRD volumes through teem's nrrd library.
#include "acquire/volume/volume_formats.hpp"

#include "core/error.hpp"

#include <teem/nrrd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace mimik {

namespace {

std::string teem_error() {
    char* err = biffGetDone(NRRD);
    std::string s = err ? err : "unknown teem error";
    free(err);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (char& c : s)
        if (c == '\n') c = ' ';
    return s;
}

// teem's message stack as one line: the innermost entry names the header field
// (its parser "_nrrdReadNrrdParse_<field>") and what is wrong; the entry above
// it quotes the line ("trouble parsing <field> info |<value>|").
std::string header_error(const std::string& path) {
    char* err = biffGetDone(NRRD);
    std::string stack = err ? err : "";
    free(err);
    std::vector<std::string> entries;
    size_t pos = 0;
    while (pos < stack.size()) {
        const size_t nl = stack.find('\n', pos);
        std::string line = stack.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
        pos = nl == std::string::npos ? stack.size() : nl + 1;
        const size_t tag = line.find("] ");
        if (tag != std::string::npos && line.compare(0, 1, "[") == 0) line = line.substr(tag + 2);
        if (!line.empty()) entries.push_back(line);
    }
    if (entries.empty()) return describe(path, "", "cannot read NRRD (teem gave no reason)");
    // "<function>: <message>"
    auto split = [](const std::string& e, std::string* fn) {
        const size_t c = e.find(": ");
        *fn = c == std::string::npos ? std::string() : e.substr(0, c);
        return c == std::string::npos ? e : e.substr(c + 2);
    };
    std::string fn;
    std::string what = split(entries.back(), &fn);
    std::string field;
    const std::string parse = "_nrrdReadNrrdParse_";
    if (fn.compare(0, parse.size(), parse) == 0) {
        field = fn.substr(parse.size());
        for (char& c : field)
            if (c == '_') c = ' ';
    }
    std::string value;
    for (const std::string& e : entries) {
        const size_t a = e.find('|'), b = e.rfind('|');
        if (a != std::string::npos && b > a) value = e.substr(a + 1, b - a - 1);
    }
    if (field == "space units" || field == "space origin" || field == "space directions" ||
        field == "measurement frame")
        what += " (a 'space' or 'space dimension' line must come before it)";
    if (field.empty()) field = "header";
    return describe(path, field, what, value);
}

struct NrrdDeleter {
    void operator()(Nrrd* n) const { nrrdNuke(n); }
};

struct IoStateDeleter {
    void operator()(NrrdIoState* s) const {
        if (s->dataFile) std::fclose(s->dataFile);
        s->dataFile = nullptr;
        nrrdIoStateNix(s);
    }
};

// teem's error messages quote the header line they could not parse into a
// fixed buffer on the stack (biff: about 1 kB); a longer line overflows it (a
// fuzzing finding: "stack smashing detected" in _biffMsgAddVL). Every header
// line but a comment is therefore held to kMaxHeaderLine bytes before teem
// sees the file; real headers' longest lines (space directions, key/value
// pairs) are a few hundred.
constexpr size_t kMaxHeaderLine = 512;

void check_header_lines(const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return;  // teem names the problem
    char magic[4] = {};
    if (std::fread(magic, 1, 4, f) != 4 || std::string(magic, 4) != "NRRD") {
        std::fclose(f);
        return;  // not a NRRD header: teem says so
    }
    std::rewind(f);
    std::string line;
    int number = 1;
    bool done = false;
    for (int c; !done && (c = std::fgetc(f)) != EOF;) {
        if (c != '\n') {
            line.push_back(char(c));
            if (line.size() <= kMaxHeaderLine) continue;
            if (line[0] == '#') {
                line.resize(1);  // a comment's length does not matter
                continue;
            }
            std::fclose(f);
            fail_input(path, "header line " + std::to_string(number),
                       "longer than " + std::to_string(kMaxHeaderLine) + " bytes", line.substr(0, 40) + "...");
        }
        // An empty line ends an attached header; the data follows.
        done = line.empty() || (line.size() == 1 && line[0] == '\r');
        line.clear();
        ++number;
    }
    std::fclose(f);
}

// Reads the header alone and checks what the data would take before teem
// allocates or reads it: a 3D volume of a known scalar type, at most
// kMaxVolumeVoxels voxels, one data file that is a regular file and holds
// enough bytes for the declared size (raw: the bytes themselves; ASCII / hex:
// one character per value at least; gzip: 1 / 1032 of them; bzip2: no bound
// but the voxel limit).
void check_nrrd_header(const std::string& path) {
    std::unique_ptr<Nrrd, NrrdDeleter> n(nrrdNew());
    std::unique_ptr<NrrdIoState, IoStateDeleter> nio(nrrdIoStateNew());
    nio->skipData = AIR_TRUE;
    nio->keepNrrdDataFileOpen = AIR_TRUE;
    check_header_lines(path);
    if (nrrdLoad(n.get(), path.c_str(), nio.get())) throw Error(ErrorKind::Input, header_error(path));
    if (n->dim != 3) fail_input(path, "dimension", "expected a 3D scalar volume", std::to_string(n->dim));
    if (n->type == nrrdTypeBlock || n->type <= nrrdTypeUnknown || n->type >= nrrdTypeLast)
        fail_input(path, "type", "unsupported voxel type", std::to_string(n->type));
    const uint64_t dims[3] = {n->axis[0].size, n->axis[1].size, n->axis[2].size};
    const uint64_t voxels = checked_voxel_count(dims, 3);
    const std::string sizes = std::to_string(dims[0]) + " " + std::to_string(dims[1]) + " " + std::to_string(dims[2]);
    if (voxels == 0)
        fail_input(path, "sizes", "a volume has 1 to 2^30 voxels (each size positive)", sizes);
    if (nio->dataFNArr && nio->dataFNArr->len > 1)
        fail_input(path, "data file", "several detached data files are not supported",
                   std::to_string(nio->dataFNArr->len) + " files");
    FILE* data = nio->dataFile;
    if (!data) fail_input(path, "data file", "cannot open the data file");
    struct stat st;
    if (fstat(fileno(data), &st) != 0 || !S_ISREG(st.st_mode))
        fail_input(path, "data file", "the data must be a regular file");
    const long at = std::ftell(data);
    const uint64_t left = uint64_t(st.st_size) - uint64_t(std::clamp<long>(at, 0, long(st.st_size)));
    const uint64_t bytes = voxels * uint64_t(nrrdTypeSize[n->type]);
    const NrrdEncoding* e = nio->encoding;
    uint64_t need = 0;  // bytes the file must hold at least
    if (e == nrrdEncodingRaw) need = bytes;
    else if (e == nrrdEncodingAscii || e == nrrdEncodingHex) need = voxels;
    else if (e == nrrdEncodingGzip) need = (bytes + kMaxDeflateRatio - 1) / kMaxDeflateRatio;
    if (need > left)
        fail_input(path, "sizes", "the header declares " + std::to_string(bytes) + " bytes of " + e->name +
                                      " data but the data file has " + std::to_string(left) + " bytes (truncated?)",
                   sizes);
}

}  // namespace

Volume read_nrrd(const std::string& path) {
    check_nrrd_header(path);
    std::unique_ptr<Nrrd, NrrdDeleter> n(nrrdNew());
    if (nrrdLoad(n.get(), path.c_str(), nullptr)) throw Error(ErrorKind::Input, header_error(path));
    if (n->dim != 3) fail_input(path, "dimension", "expected a 3D scalar volume", std::to_string(n->dim));
    if (n->type == nrrdTypeBlock || n->type <= nrrdTypeUnknown || n->type >= nrrdTypeLast)
        fail_input(path, "type", "unsupported voxel type", std::to_string(n->type));
    Volume v;
    v.source = path;
    v.nx = int(n->axis[0].size);
    v.ny = int(n->axis[1].size);
    v.nz = int(n->axis[2].size);
    // Space: LPS as is; RAS and LAS flipped to LPS.
    Eigen::Vector3d flip(1, 1, 1);
    bool has_space = n->spaceDim > 0;
    if (has_space) {
        if (n->spaceDim != 3) fail_input(path, "space dimension", "expected 3", std::to_string(n->spaceDim));
        switch (n->space) {
            case nrrdSpaceLeftPosteriorSuperior: break;
            case nrrdSpaceRightAnteriorSuperior: flip = {-1, -1, 1}; break;
            case nrrdSpaceLeftAnteriorSuperior: flip = {1, -1, 1}; break;
            case nrrdSpaceScannerXYZ:
            case nrrdSpaceUnknown: break;  // "space dimension: 3" without a name: taken as LPS
            default:
                fail_input(path, "space", "unsupported space (need LPS, RAS or LAS)",
                           airEnumStr(nrrdSpace, n->space));
        }
    }
    for (int a = 0; a < 3; ++a) {
        const NrrdAxisInfo& ax = n->axis[a];
        if (has_space) {
            Eigen::Vector3d d(ax.spaceDirection[0], ax.spaceDirection[1], ax.spaceDirection[2]);
            if (!d.allFinite() || d.norm() <= 0)
                fail_input(path, "space directions[" + std::to_string(a) + "]", "must be a non-zero vector");
            d = d.cwiseProduct(flip);
            v.spacing_mm[a] = d.norm();
            v.direction.col(a) = d / d.norm();
        } else {
            const double s = ax.spacing;
            v.spacing_mm[a] = (std::isfinite(s) && s > 0) ? s : 1.0;
            v.direction.col(a) = Eigen::Vector3d::Unit(a);
        }
    }
    if (has_space) v.orientation_from = "NRRD space directions";
    if (has_space && std::isfinite(n->spaceOrigin[0]))
        v.origin_mm = Eigen::Vector3d(n->spaceOrigin[0], n->spaceOrigin[1], n->spaceOrigin[2]).cwiseProduct(flip);
    v.hu.resize(v.size());
    double (*lookup)(const void*, size_t) = nrrdDLookup[n->type];
    for (size_t i = 0; i < v.hu.size(); ++i) v.hu[i] = float(lookup(n->data, i));
    bool finite = std::all_of(v.hu.begin(), v.hu.end(), [](float x) { return std::isfinite(x); });
    if (!finite) fail_input(path, "data", "contains non-finite values");
    v.validate();
    return v;
}

void write_nrrd(const Volume& volume, const std::string& path) {
    volume.validate();
    std::vector<int16_t> data(volume.size());
    for (size_t i = 0; i < data.size(); ++i)
        data[i] = int16_t(std::lround(std::clamp(volume.hu[i], -1024.f, 3071.f)));
    std::unique_ptr<Nrrd, void (*)(Nrrd*)> n(nrrdNew(), [](Nrrd* p) { nrrdNix(p); });
    const std::string tmp = path + ".tmp-" + std::to_string(getpid()) + ".nrrd";
    auto fail = [&](const std::string& what) -> void {
        std::remove(tmp.c_str());
        throw Error(ErrorKind::Io, path + ": cannot write NRRD: " + what);
    };
    if (nrrdWrap_va(n.get(), data.data(), nrrdTypeShort, 3, size_t(volume.nx), size_t(volume.ny), size_t(volume.nz)))
        fail(teem_error());
    nrrdSpaceSet(n.get(), nrrdSpaceLeftPosteriorSuperior);
    double dirs[3][NRRD_SPACE_DIM_MAX];
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < NRRD_SPACE_DIM_MAX; ++c)
            dirs[a][c] = c < 3 ? volume.direction(c, a) * volume.spacing_mm[a] : AIR_NAN;
    nrrdAxisInfoSet_va(n.get(), nrrdAxisInfoSpaceDirection, dirs[0], dirs[1], dirs[2]);
    int kinds[3] = {nrrdKindDomain, nrrdKindDomain, nrrdKindDomain};
    nrrdAxisInfoSet_nva(n.get(), nrrdAxisInfoKind, kinds);
    const double origin[3] = {volume.origin_mm.x(), volume.origin_mm.y(), volume.origin_mm.z()};
    nrrdSpaceOriginSet(n.get(), origin);
    NrrdIoState* nio = nrrdIoStateNew();
    if (nrrdEncodingGzip->available()) {
        nio->encoding = nrrdEncodingGzip;
        nio->zlibLevel = 1;
    }
    const int bad = nrrdSave(tmp.c_str(), n.get(), nio);
    nrrdIoStateNix(nio);
    if (bad) fail(teem_error());
    if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename failed");
}

}  // namespace mimik
