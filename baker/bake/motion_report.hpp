#pragma once
// The bake's report of facial motion: for every action unit and emotion, the
// displacement of the named points (landmark_motion.hpp) in the head's own frame,
// and every published measurement of formats/facial_motion.json beside what this
// head does (the action units of the movement at full intensity, summed).

#include "bake/bake_expressions.hpp"
#include "bake/facial_motion.hpp"
#include "bake/landmark_motion.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace mimik {

// What this head does for one measurement: the value per side (or one value).
struct MeasuredCheck {
    MotionMeasurement measurement;  // a copy: the report outlives the data it was measured against
    std::vector<std::pair<std::string, double>> values;  // e.g. {"mouth_corner_l", 8.4}, ...
    bool within = false;  // every value inside [lo_mm, hi_mm]
    std::string note;     // why it could not be measured (a missing point, AU)
};

struct MotionReport {
    std::vector<SkinPoint> points;
    std::vector<std::string> missing_points;
    // Per field: name ("AU12", "happiness"), kind ("action_unit", "emotion"), and per
    // point its displacement in the report axes (x left, y up, z forward; mm).
    struct FieldMotion {
        std::string name, kind;
        std::vector<Eigen::Vector3d> motion;  // same order as points
        double lip_gap_mm = -1;
    };
    std::vector<FieldMotion> fields;
    std::vector<MeasuredCheck> checks;
    double chin_follow = -1;  // AU 26: chin skin motion along the mandible's / the mandible's motion there
};

// The field of a sum of action units at full intensity ("6+12"); throws
// Error(Input) naming `where` for an AU the bake lacks.
Eigen::MatrixXd action_units_field(const ExpressionBake& bake, const std::string& recipe, const std::string& where);

MotionReport motion_report(const HeadModel& head, const ExpressionBake& bake, const FacialMotionData& data);

// Text table (what the CLI prints) and JSON (stored in the .mimik's metadata as
// "motion", shown by inspect).
std::string motion_report_text(const MotionReport& report);
nlohmann::json motion_report_json(const MotionReport& report);

// The measured rows of a stored report (metadata "motion"), one line each:
// "maximal smile (AU 6+12) mouth_corner: 8.4 / 8.6 mm, measured 6.5 .. 12.1 (jorge2012), inside".
std::vector<std::string> measured_lines(const nlohmann::json& motion);

}  // namespace mimik
