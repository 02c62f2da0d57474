#pragma once
// FACS action units as groups of muscles (formats/facs.json, after Koch et al.
// 1998 Table 1) with the FACS intensity letters A..E.

#include "muscles/muscle_template.hpp"

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mimik {

struct ActionUnit {
    int number = 0;     // FACS number, e.g. 12
    std::string name;   // e.g. "lip corner puller"
    // Full muscle names (sides expanded) and their activation at full intensity.
    std::vector<std::pair<std::string, double>> muscles;
    double jaw_deg = 0; // mandible rotation at full intensity (degrees, opening positive)
    double lids = 0;    // closure of both eyelids at full intensity (0 open .. 1 closed: AU 43, 45)
    double jaw_forward_mm = 0;  // protrusion of the mandible at full intensity (mm: AU 29)
    // Laterotrusion at the lower incisal point at full intensity (mm: AU 30). A
    // sideways unit needs a side, which names the direction (L30: toward the
    // subject's left); its bilateral form moves nothing and is not baked.
    double jaw_lateral_mm = 0;
    // The lips held together against a jaw opening of this angle at full
    // intensity (degrees: AU 8, lips toward each other, with AU 26's angle, so
    // that AU 26 + AU 8 opens the jaw behind closed lips, as a tracker's jawOpen
    // + mouthClose do).
    double lips_closed_jaw_deg = 0;
    // The eyelid margins' motion with the gaze at full intensity (AU 61-64, the
    // skin around the eye, not the eyeball: ARKit's eyeLook* shapes), in the head
    // frame of muscles/template_frame.hpp (x toward the subject's left, y up,
    // mm): upper margin x, y, lower margin x, y, at the margin's landmarks
    // (bake/eyelid_fields.hpp). The same for both eyes; a side names the eye.
    // formats/facs.json: "gaze"; "lid_margins" for a unit that moves the margins
    // without turning the eyes (AU 6, 7 raise the lower lid), the same fields.
    std::array<double, 4> gaze_mm{};
    // The lips rolled in over the teeth at full intensity (AU 28, lip suck): the
    // middle of each lip's free margin (the mouth cut's side) moves by this in the
    // head frame (y up, z forward, mm): upper y, z, lower y, z (bake/lip_roll_fields.hpp).
    // A unit in the blendshape notation T28 / B28 moves the top / bottom lip only.
    std::array<double, 4> lip_roll_mm{};
    // The puff (AU 34): air in the closed mouth, the largest motion of the skin
    // at full intensity (mm, bake/cheek_puff.hpp).
    double puff_mm = 0;
    // The tongue shown (AU 19): how far its tip passes the lips' contact line at
    // full intensity (mm). The tongue is an inner surface, not skin: it moves
    // with the mandible and, by this, forward out of the mouth
    // (bake/inner_surfaces.hpp tongue_out); the unit moves no skin of its own.
    double tongue_out_mm = 0;
    // ... and its dorsum's height above the lower incisal edge as it passes the
    // teeth (mm; given with tongue_out_mm).
    double tongue_lift_mm = 0;
    bool sideways() const { return jaw_lateral_mm != 0; }
    bool gazes() const { return gaze_mm != std::array<double, 4>{}; }
    bool rolls_lips() const { return lip_roll_mm != std::array<double, 4>{}; }
    bool puffs() const { return puff_mm != 0; }
    bool shows_tongue() const { return tongue_out_mm != 0; }

    // The standard code, two digits at least ("AU01", "AU12"), as OpenFace and
    // py-feat name action units; the .mimik field and metadata name.
    std::string id() const { return (number < 10 ? "AU0" : "AU") + std::to_string(number); }
};

// The unit fields of the gaze's lid motion, 1 mm of one margin component of one
// eye each: "gaze_l_upper_x" ... "gaze_r_lower_y" (eye 'l' or 'r', component k
// of ActionUnit::gaze_mm); a stored MUSCLE field each, so an editor can name them.
std::string gaze_field_name(char eye, int component);

// The unit fields of the lips' roll, 1 mm of one lip margin's middle along one
// axis each: "lip_roll_upper_y", "lip_roll_upper_z", "lip_roll_lower_y",
// "lip_roll_lower_z" (component k of ActionUnit::lip_roll_mm); stored MUSCLE fields.
std::string lip_roll_field_name(int component);

struct FacsTable {
    std::string path;
    std::map<char, double> intensities;  // 'A'..'E' -> fraction of full activation
    std::vector<ActionUnit> action_units;

    // The references the bake solves the jaw's other movements, the puff and the
    // tongue's show at:
    // the largest of the units' (0 where no unit has the movement).
    struct JawMoveReferences {
        double forward_mm = 0, lateral_mm = 0, lips_closed_jaw_deg = 0, puff_mm = 0, tongue_out_mm = 0;
        double tongue_lift_mm = 0;  // the lift of the unit with the largest tongue_out_mm
    };
    JawMoveReferences jaw_move_references() const;

    const ActionUnit* find(int number) const;
    // The fraction of a letter; throws Error(Input) naming `where` for an unknown letter.
    double intensity(char letter, const std::string& where) const;
};

// Reads and validates a FACS table against the muscle template (every muscle
// must exist in it, as base name for both sides or as full name).
// Throws Error(Input) naming the file, the field and the value.
FacsTable load_facs(const std::string& path, const MuscleTemplate& muscles);
FacsTable default_facs(const MuscleTemplate& muscles);

}  // namespace mimik
