#pragma once
// Muscles over a flat sheet of skin at z = 0 (outward normal +z), shared by the
// muscle model's hand-computed cases and the attached-force cases.

#include "muscles/place_muscles.hpp"

namespace mimik {

// A linear muscle from (30, 0, 0) in the skin to its origin 8 mm deep at x = 0.
inline PlacedMuscle flat_linear_muscle() {
    PlacedMuscle m;
    m.origin = {0, 0, -8};
    m.insertion = {30, 0, 0};
    m.insertion_normal = {0, 0, 1};
    m.origin_normal = {0, 0, 1};
    m.width_mm = 8;
    m.kappa = 1.5;
    m.force_n = 3.0;
    return m;
}

// A ring round the origin, semi-axes 20 x 10 mm, half its pull toward the centre.
inline PlacedMuscle flat_ring() {
    PlacedMuscle m;
    m.type = MuscleType::Sphincter;
    m.centre = {0, 0, 0};
    m.axis_u = {1, 0, 0};
    m.axis_v = {0, 1, 0};
    m.normal = {0, 0, 1};
    m.semi_axes_mm = {20, 10};
    m.centre_pull = 0.5;
    m.force_n = 2.0;
    return m;
}

}  // namespace mimik
