#pragma once
// The published measurements of facial and jaw motion the bake is calibrated
// on and checked against (formats/facial_motion.json): landmark displacements
// in posed movements, the jaw's angles and the incisal radius, muscle tension
// and the sphincters' closing forces, each with its study.

#include <string>
#include <vector>

namespace mimik {

// One row of formats/facial_motion.json "displacements".
struct MotionMeasurement {
    std::string movement;      // "maximal smile"
    std::string action_units;  // "6+12"
    std::string landmark;      // "mouth_corner" (both sides), "lip_gap", "chin", ...
    double lo_mm = 0, hi_mm = 0;  // the measured range: mean -/+ sd, the given range, or [0, max]
    double mean_mm = 0;        // the mean, or the midpoint of a range
    std::string study;         // key of "studies"
    bool calibrate = false;    // used by the muscle calibration
    std::string direction;
};

struct FacialMotionData {
    std::string path;
    std::vector<MotionMeasurement> displacements;
    double au26_deg = 0, au27_deg = 0;       // jaw angles of AU 26 / 27 at full intensity
    double incisal_radius_mm = 0;           // the lower incisal point's distance from the condylar axis
    double au26_opening_mm = 0;             // AU 26's incisal opening
    // The tongue shown (AU 19): its measured stretch in protrusion times the
    // measured length (the tip's advance past the lips), and half AU 26's opening
    // (its dorsum over the lower incisors); formats/facs.json AU 19 takes these.
    double tongue_out_mm = 0, tongue_lift_mm = 0;
    double specific_tension_kpa = 0;        // of human muscle in vivo
    // Measured closing forces of the sphincters (muscles.sphincter_forces): the
    // force group they fix and the force (N; a range's geometric mean).
    struct SphincterForce {
        std::string group;
        double force_n = 0;
    };
    std::vector<SphincterForce> sphincter_forces;
};

// Reads and validates formats/facial_motion.json; throws Error(Input) naming the
// file, the field and the value.
FacialMotionData load_facial_motion(const std::string& path);
FacialMotionData default_facial_motion();

}  // namespace mimik
