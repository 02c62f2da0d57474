#pragma once
// Cleanup of a raw scan mesh, unit-free (tolerances relative to its size).

#include "acquire/scan/scan_types.hpp"

#include <string>
#include <vector>

namespace mimik {

// In place, in this order: merges vertices at the same position (STL soups,
// split seams), removes degenerate faces (repeated or collinear corners),
// duplicate faces, faces beyond the second on a non-manifold edge, connected
// parts (faces joined across the edges two faces share, and through shared
// corners where neither piece has a face on a non-manifold seam: a sheet
// welded on along such a seam is a part of its own) whose area is below min_area_fraction of the largest one
// (eyes, teeth, eyelashes, hair bits, floating noise), helper layers and slabs,
// and unreferenced vertices. Each step that
// removes something appends "<what>: <count>" to removed.
// Throws Error(Input) if nothing is left.
void clean_scan(ScanMesh& mesh, double min_area_fraction, std::vector<std::string>* removed,
                const std::string& name = "scan");

// Keeps only faces with keep[f] != 0 (TC/FTC follow) and drops unreferenced vertices.
void keep_faces(ScanMesh& mesh, const std::vector<char>& keep);

}  // namespace mimik
