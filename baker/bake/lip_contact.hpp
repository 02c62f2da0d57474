#pragma once
// The lips pressed on each other. The mouth is a cut in the skin (the lips'
// contact line, core/head_model.hpp SkinCut), so the lips part when the jaw
// drops; but a muscle that draws the lips together (orbicularis oris in AU 23
// and 24, the lip elevators and depressors against each other) would push one
// lip through the other, since the linear skin knows no contact. A field whose
// lips cross is solved again with the pairs of the cut tied (a zero-length
// penalty spring per pair): the lips then stay in contact and the pressure
// between them is carried, as it is in a pressed mouth. A field that opens the
// lips keeps its free solution. Contact is decided per unit field (muscle or
// jaw), so the blend stays linear in each field.

#include "core/head_model.hpp"
#include "fem/skin_model.hpp"

#include <Eigen/Core>

namespace mimik {

// The head's mouth cut (the lips' contact line), or null.
const SkinCut* mouth_cut(const HeadModel& head);

// How far a displacement field pushes the upper lip through the lower one (mm):
// the largest (d_lower - d_upper) . n over the mouth cut's pairs, n the rest
// direction from the lower lip's side of the pair to the upper's (from their
// triangles' centroids); 0 when the head has no mouth cut or the lips part.
double lip_crossing_mm(const HeadModel& head, const Eigen::MatrixXd& field);

// The skin model with the mouth cut's pairs tied. The tie stiffness is 1e4
// times the stiffest tissue spring: under the largest muscle load (~10 N) the
// tied lips part by < 1e-3 mm, while the factorisation stays well conditioned
// in double precision.
fem::SkinModel lips_tied_model(const HeadModel& head);

// A field crossing the lips by more than this is solved with the lips tied
// (mm): a tenth of a millimetre is below what a rendered face shows.
inline constexpr double kLipCrossingToleranceMm = 0.1;

}  // namespace mimik
