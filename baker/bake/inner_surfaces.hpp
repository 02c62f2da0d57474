#pragma once
// What a renderer must show behind the skin's openings once they open: a pocket
// behind the lips (the mouth's cavity, a dark surface) and the eyeballs behind
// the lids. They are not part of the FEM: each of their vertices moves as a
// fixed combination of skin nodes (the pocket with the lips, the eyeballs not
// at all, their fornix with the lid margins), so every field of the bake carries over to them.
//
// The teeth and the tongue: the upper teeth stay with the skull; the lower
// teeth and the tongue move with the mandible (on_mandible). Each arch is a
// band of crowns with their gingiva on a parabola behind the lips' contact line
// (the teeth are not in a scan: dental proportions from the literature, the
// constants in inner_surfaces.cpp), the tongue a sheet in the pocket's lower
// half. Their texture is a strip of enamel with a line between teeth and the
// gingiva above.
//
// The pocket: at each node pair of the mouth cut (upper copy U, lower copy L at
// P), a cross-section curve into the head
//   Q(t) = P - D sin(pi t) f + H sin(2 pi t) u,  t in [0, 1]
// (f and u the head's forward and up, the landmarks' template frame; D half the
// mouth's width, H = D / 4: a rendering shape, not a measurement), closed at
// the mouth corners. Every cross-section goes the same way, so neighbouring
// ones never cross: taken along each node's skin normal, the tilted normals of
// the philtrum and the lip tubercle threw the deep end of a section millimetres
// sideways past its neighbour's, folding the sheet (89 of its edges on the
// ICT head), and a renderer culling back faces showed the background through
// the mouth. a vertex at t moves as cos^2(pi t / 2) of U plus
// sin^2(pi t / 2) of L, so the upper half goes with the upper lip and the lower
// half with the lower lip. Its texture coordinates point at a block of the
// cavity's colour appended to the texture.
//
// The crown: a range scan's horizontal rays graze the top of the head, and the
// skin ends at the highest row whose rays all have skin (surface/range_grid
// trim_crown), in one ring round the cylinder. A spherical cap over that ring,
// meeting the scalp at its mean slope there, closes it (inner_surfaces.cpp:
// crown_rims and the cap's formula); rigid, in the rim's colours.
//
// The eyeballs: a spherical cap of HeadModel::eyes' radius about its centre,
// facing the opening, reaching 20 degrees past the margins (under the lids as
// far as a lid raise uncovers), textured by the head's texture map (the scanned
// eye); a skirt from its edge backward; and the fornix, a band from every
// margin node to the globe along the node's line to the centre, which closes
// the opening (each segment moves with its margin node).

#include "core/head_model.hpp"
#include "core/image.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdint>
#include <string>
#include <vector>

namespace mimik {

struct InnerSurfaces {
    Eigen::MatrixXd V;                   // #W x 3 rest positions (mm)
    Eigen::MatrixXi F;                   // triangles over V, facing the viewer who looks in
    Eigen::MatrixXd TC;                  // #W x 2 texture coordinates (in `texture`), or empty
    Eigen::SparseMatrix<double> follow;  // #W x #skin nodes: a vertex's motion from the nodes'
    // #W: 1 for the vertices that move with the mandible (the lower teeth, the
    // tongue): their motion is the mandible's own rigid motion in each field
    // (bake/to_asset.hpp mandible_motion), not a combination of skin nodes.
    std::vector<uint8_t> on_mandible;
    Image texture;                       // the head's texture with the cavity block, or empty
    Eigen::MatrixXd skin_TC;             // the skin's texture coordinates in `texture`
    // The tongue shown (AU 19, TongueShow): #W x 3, the tongue's vertices'
    // displacement out of the mouth in the mandible's rest frame (the asset adds
    // it to the mandible's own motion); zero elsewhere, empty without a show.
    Eigen::MatrixXd tongue_out;
    // in this order: the pocket, the teeth, the tongue, the eyeballs, the crown's cap
    int pocket_vertices = 0, teeth_vertices = 0, tongue_vertices = 0, eyeball_vertices = 0, crown_vertices = 0;
};

// Cavity colour of the pocket (RGB 0..255).
extern const unsigned char kMouthCavityRgb[3];

// How far the tongue comes out when shown (FACS AU 19; formats/facs.json
// tongue_out_mm and tongue_lift_mm): its tip passes the lips' contact line at
// the mid-line by out_mm; over the lower incisors its dorsum lies lift_mm above
// their incisal edge; the root stays. The tip is rounded (a half circle over
// the tongue's width) and, past the lips, the dorsum hangs over the lower lip
// (inner_surfaces.cpp: the angle, a rendering choice).
struct TongueShow {
    double out_mm = 0, lift_mm = 0;
};

// The pocket of the mouth cut and the eyeball of every open eye; empty when the
// head has neither. With a tongue show (out_mm > 0), tongue_out its field. The texture is the head's with rows of the cavity colour
// added at the bottom (the skin's texture coordinates rescaled into skin_TC); a
// head without texture gets one of the renderer's skin tone.
InnerSurfaces inner_surfaces(const HeadModel& head, const TongueShow& show = {});

}  // namespace mimik
