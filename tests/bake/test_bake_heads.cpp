// The bake on the heads the pipeline makes: the built-in phantom (volume mode)
// and, when the shared data is present, the real range scan james (scan mode).
// The landmark directions of issue 6 must hold on both.
#include <doctest/doctest.h>

#include "bake/bake_expressions.hpp"
#include "bake/calibrate_forces.hpp"
#include "bake/eyelid_fields.hpp"
#include "bake/inner_surfaces.hpp"
#include "bake/lip_contact.hpp"
#include "bake/blendshape_table.hpp"
#include "bake/landmark_motion.hpp"
#include "bake/to_asset.hpp"
#include "bake/motion_report.hpp"
#include "calibration_heads.hpp"
#include "expression_checks.hpp"
#include "mimik.h"
#include "normal_checks.hpp"
#include "write/mimik_writer.hpp"
#include "muscles/jaw_rotation.hpp"
#include "muscles/template_frame.hpp"
#include "surface/smooth_opening_borders.hpp"
#include "tissue/build_head_model.hpp"

#include "acquire/volume/head_phantom.hpp"
#include "acquire/volume/read_volume_head.hpp"
#include "acquire/volume/scan_volume.hpp"
#include "acquire/scan/scan.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

using namespace mimik;

namespace {

const MeasuredCheck* row(const MotionReport& r, const std::string& movement) {
    for (const MeasuredCheck& c : r.checks)
        if (c.measurement.movement == movement) return &c;
    return nullptr;
}

// The head against the published measurements (formats/facial_motion.json):
// what holds on every head is checked, the rest is printed with the report.
// Each action unit moves its characteristic point the way FACS (2002)
// describes it, by at least kMinMm, read from the bake's motion report (head
// frame: x toward the subject's left, y up, z forward): "lat" away from the
// mid-line, "med" toward it (mirrored between the sides), "gap" the lower
// lip's y less the upper lip's (the lips closing on each other). Both sides of
// a paired point. A point the head lacks (the phantom has no nose-wing
// landmarks) is skipped and said so.
void check_au_directions(const MotionReport& r) {
    constexpr double kMinMm = 0.3;  // the emotions' direction checks' threshold (expression_checks.hpp)
    struct Rule {
        const char* au;
        const char* point;  // "lip_upper", "chin", ...; a paired point without its _l / _r
        const char* axis;   // "x", "y", "z", "lat", "med", "gap"
        int sign;
        const char* what;   // FACS 2002
    };
    static const Rule rules[] = {
        {"AU01", "brow_inner", "y", 1, "inner brow raiser"},   {"AU02", "brow_outer", "y", 1, "outer brow raiser"},
        {"AU04", "brow_mid", "y", -1, "brow lowerer"},          {"AU04", "brow_mid", "med", 1, "brows drawn together"},
        {"AU05", "lid_upper", "y", 1, "upper lid raiser"},      {"AU06", "lid_lower", "y", 1, "cheek raiser"},
        {"AU07", "lid_lower", "y", 1, "lid tightener"},         {"AU09", "ala", "y", 1, "nose wrinkler"},
        {"AU10", "lip_upper", "y", 1, "upper lip raiser"},      {"AU11", "lip_upper", "y", 1, "nasolabial deepener"},
        {"AU12", "mouth_corner", "y", 1, "lip corner puller"},  {"AU12", "mouth_corner", "lat", 1, "lip corner puller"},
        {"AU13", "mouth_corner", "y", 1, "sharp lip puller"},   {"AU14", "mouth_corner", "z", -1, "dimpler"},
        {"AU15", "mouth_corner", "y", -1, "lip corner depressor"}, {"AU16", "lip_lower", "y", -1, "lower lip depressor"},
        {"AU17", "chin", "y", 1, "chin raiser"},                {"AU17", "lip_lower", "y", 1, "chin raiser"},
        {"AU18", "mouth_corner", "med", 1, "lip pucker"},       {"AU20", "mouth_corner", "lat", 1, "lip stretcher"},
        {"AU22", "lip_lower", "z", 1, "lip funneler"},          {"AU22", "mouth_corner", "med", 1, "lip funneler"},
        {"AU23", "mouth_corner", "med", 1, "lip tightener"},    {"AU24", "lips", "gap", 1, "lip pressor"},
        {"AU25", "lip_lower", "y", -1, "lips part"},            {"AU26", "lip_lower", "y", -1, "jaw drop"},
        {"AU27", "lip_lower", "y", -1, "mouth stretch"},        {"AU28", "lip_upper", "z", -1, "lip suck"},
        {"AU28", "lip_lower", "z", -1, "lip suck"},             {"AU29", "chin", "z", 1, "jaw thrust"},
        {"AU43", "lid_upper", "y", -1, "eyes closed"},          {"AU45", "lid_upper", "y", -1, "blink"},
    };
    auto point = [&](const std::string& name) -> int {
        for (size_t i = 0; i < r.points.size(); ++i)
            if (r.points[i].name == name) return int(i);
        return -1;
    };
    int checked = 0, failed = 0;
    for (const Rule& rule : rules) {
        const MotionReport::FieldMotion* f = nullptr;
        for (const MotionReport::FieldMotion& m : r.fields)
            if (m.name == rule.au) f = &m;
        CAPTURE(rule.au);
        REQUIRE(f);
        const std::string p = rule.point, axis = rule.axis;
        const bool paired = p != "lip_upper" && p != "lip_lower" && p != "chin" && p != "lips";
        for (const char* side : paired ? std::vector<const char*>{"_l", "_r"} : std::vector<const char*>{""}) {
            double c = 0;
            if (axis == "gap") {
                const int up = point("lip_upper"), low = point("lip_lower");
                if (up < 0 || low < 0) continue;
                c = f->motion[size_t(low)].y() - f->motion[size_t(up)].y();
            } else {
                const int i = point(p + side);
                if (i < 0) {
                    std::printf("  %s (%s): this head has no point %s%s\n", rule.au, rule.what, rule.point, side);
                    continue;
                }
                const Eigen::Vector3d d = f->motion[size_t(i)];
                const double lateral = std::string(side) == "_l" ? d.x() : -d.x();
                c = axis == "x" ? d.x() : axis == "y" ? d.y() : axis == "z" ? d.z() : axis == "lat" ? lateral : -lateral;
            }
            c *= rule.sign;
            ++checked;
            if (c < kMinMm) {
                ++failed;
                std::printf("  %s (%s): %s%s moves %.2f mm %s%s (at least %.1f expected)\n", rule.au, rule.what,
                            rule.point, side, c, rule.sign > 0 ? "+" : "-", rule.axis, kMinMm);
            }
            CAPTURE(rule.point);
            CAPTURE(side);
            CHECK(c >= kMinMm);
        }
    }
    std::printf("  action units' directions: %d of %d right\n", checked - failed, checked);
}

void check_measured_motion(const HeadModel& head, const ExpressionBake& b, double min_chin_follow,
                           double max_lid_travel_mm = 0, bool opening_in_range = true) {
    const MotionReport r = motion_report(head, b, default_facial_motion());
    std::printf("%s", motion_report_text(r).c_str());
    check_au_directions(r);
    // The smile's mouth corner inside the range of 100 spontaneous smiles, the
    // inner canthus nearly still (Feng 2015).
    const MeasuredCheck* smile = row(r, "spontaneous smile");
    REQUIRE(smile);
    CHECK(smile->within);
    // ... and inside the maximal smile's (Jorge 2012), which the force is fitted on.
    const MeasuredCheck* maximal = row(r, "maximal smile");
    REQUIRE(maximal);
    CHECK(maximal->within);
    const MeasuredCheck* canthus = row(r, "smile (associated motion)");
    REQUIRE(canthus);
    CHECK(canthus->within);
    // The brow's middle in a maximal brow raise and a frown (Jorge 2012), on
    // both sides, the calibration heads and the ICT head alike.
    for (const char* movement : {"maximal brow raise", "frown"}) {
        const MeasuredCheck* brow = row(r, movement);
        REQUIRE(brow);
        CAPTURE(movement);
        CHECK(brow->within);
    }
    // A blink closes every open eye (gap < 1 mm) and the lid travels the
    // measured eye-closure distance.
    for (size_t i = 0; i < b.au_names.size(); ++i) {
        if (b.au_names[i] != "AU45") continue;
        for (const LidOpening& eye : head.eyes) {
            const double gap = lid_gap_mm(head, eye, b.au_fields[i]);
            const double rest = lid_gap_mm(head, eye, Eigen::MatrixXd::Zero(head.V.rows(), 3));
            std::printf("  AU45 %s lid gap %.2f mm (at rest %.2f mm)\n", eye.name.c_str(), gap, rest);
            CHECK(gap < 1.0);
        }
    }
    if (!head.eyes.empty()) {
        const MeasuredCheck* closure = row(r, "eye closure");
        REQUIRE(closure);
        if (max_lid_travel_mm > 0)
            for (const auto& [point, mm] : closure->values) CHECK(mm <= max_lid_travel_mm);
        else
            CHECK(closure->within);
    }
    // The mouth opens: AU 26 parts the lips, AU 27 as far as the measured
    // maximal openings (47.5 .. 58.7 mm; on a head not calibrated on, at
    // least the range's low end and no further than the bone carries the lower
    // lip: the jaw field's rotation at its distance from the condyle axis,
    // scaled to AU 27's angle), and the chin follows the mandible (90 % aimed for; the jaw's
    // fields are corotated, docs/fem.md).
    double gap26 = -1, gap27 = -1;
    for (const MotionReport::FieldMotion& f : r.fields) {
        if (f.name == "AU26") gap26 = f.lip_gap_mm;
        if (f.name == "AU27") gap27 = f.lip_gap_mm;
    }
    std::printf("  lip gap AU26 %.1f mm, AU27 %.1f mm; chin follows %.0f %%\n", gap26, gap27, 100 * r.chin_follow);
    CHECK(gap26 >= 8.0);
    const MeasuredCheck* opening = row(r, "maximal mouth opening");
    REQUIRE(opening);
    if (opening_in_range) {
        CHECK(opening->within);
    } else {
        const ActionUnit* au27 = b.facs.find(27);
        REQUIRE(au27);
        const Eigen::Vector3d lip = head.landmarks.at("lip_lower") - b.jaw_axis.centre();
        const double radius = (lip - lip.dot(b.jaw_axis.direction()) * b.jaw_axis.direction()).norm();
        // the jaw's field is the rotation by reference_deg, scaled (the blend)
        const double ref = b.jaw_axis.reference_deg;
        const double chord = au27->jaw_deg / ref * 2 * radius * std::sin(0.5 * ref * M_PI / 180);
        std::printf("  AU27 lip gap %.2f mm: the bone's motion at the lower lip %.2f mm (%.1f mm from the condyle "
                    "axis, the field's %.1f degrees scaled to %.1f)\n",
                    gap27, chord, radius, ref, au27->jaw_deg);
        CHECK(gap27 >= opening->measurement.lo_mm);
        CHECK(gap27 <= chord);
    }
    CHECK(gap27 > 0);
    CHECK(r.chin_follow >= min_chin_follow);
}

// The jaw's other movements (AU 8, 29, 30): the lips close behind a dropped jaw,
// the chin follows a thrust and a sideways move of the mandible, and the lower
// lip slides along the upper one instead of dragging it.
void check_jaw_moves(const HeadModel& head, const ExpressionBake& b, const Eigen::Matrix3d& axes) {
    REQUIRE(b.lips_closed.baked());
    REQUIRE(b.jaw_forward.baked());
    REQUIRE(b.jaw_left.baked());
    REQUIRE(b.jaw_right.baked());
    FieldRecipe open_closed, open;
    open.jaw_deg = open_closed.jaw_deg = b.facs.find(26)->jaw_deg;
    open_closed.lips_closed_jaw_deg = b.facs.find(8)->lips_closed_jaw_deg;
    const double gap_open = lip_gap_mm(head, b.field(open)), gap_closed = lip_gap_mm(head, b.field(open_closed));
    const Eigen::Vector3d chin_open = test::in_frame(axes, test::motion_at(head, b.field(open), "pogonion"));
    const Eigen::Vector3d chin_closed = test::in_frame(axes, test::motion_at(head, b.field(open_closed), "pogonion"));
    std::printf("  AU26 lip gap %.1f mm, AU26+AU08 %.2f mm; chin drops %.1f / %.1f mm\n", gap_open, gap_closed,
                -chin_open.y(), -chin_closed.y());
    CHECK(gap_closed < 1.0);
    CHECK(-chin_closed.y() > 0.5 * -chin_open.y());  // the jaw still drops behind the closed lips
    const Eigen::Vector3d pg = head.landmarks.at("pogonion");
    struct Move {
        const JawMoveField* field;
        MandibleMove motion;
        int axis;
        double sign;
    };
    for (const Move& m : {Move{&b.jaw_forward, jaw_protrusion(b.jaw_axis, b.jaw_forward.reference), 2, 1.0},
                          Move{&b.jaw_left, jaw_laterotrusion(b.jaw_axis, b.jaw_left.reference), 0, 1.0},
                          Move{&b.jaw_right, jaw_laterotrusion(b.jaw_axis, -b.jaw_right.reference), 0, -1.0}}) {
        CAPTURE(m.field->name);
        const double bone = m.sign * test::in_frame(axes, m.motion.apply(pg) - pg)(m.axis);
        const Eigen::Vector3d chin = test::in_frame(axes, test::motion_at(head, m.field->field, "pogonion"));
        const Eigen::Vector3d upper = test::motion_at(head, m.field->field, "lip_upper");
        const Eigen::Vector3d lower = test::motion_at(head, m.field->field, "lip_lower");
        std::printf("  %s: bone at the chin %.1f mm, chin %.1f mm along it; lower lip %.1f mm, upper lip %.1f mm\n",
                    m.field->name.c_str(), bone, m.sign * chin(m.axis), lower.norm(), upper.norm());
        // The bone at the chin moves as far as at the incisal point, more or less
        // as the chin lies in front of or behind it (james's chin: 0.74 of it);
        // the chin's skin follows it (corotated like the opening: 85-100 % on
        // the three heads, 70-80 % when they were solved linearly).
        CHECK(bone > 0.6 * m.field->reference);
        CHECK(m.sign * chin(m.axis) > 0.6 * bone);
        CHECK(upper.norm() < 0.4 * lower.norm());
    }
}

// The written file's normals (issue 17): the stored rest normals are the
// recomputed ones, a field's blended normal deltas exact at weight 1, and the
// linear blend within a degree on average for mixes and a tracker frame (a
// blink, a smile, a talking jaw by their ARKit names, the other shapes at the
// noise a tracker reports), the way mimik-bench FILE measures them.
void check_file_normals(const HeadModel& head, const ExpressionBake& b) {
    AssetOptions ao;
    ao.keep_muscle_fields = ao.keep_force_fields = false;
    ao.blendshapes = blendshape_recipes(default_blendshapes(), b);
    const std::vector<uint8_t> bytes = encode_mimik(to_asset(head, b, ao));
    mimik_avatar* a = nullptr;
    REQUIRE(mimik_load_memory(bytes.data(), bytes.size(), nullptr, &a) == MIMIK_SUCCESS);
    const test::NormalAngles rest = test::rest_normal_error(a);
    CHECK(rest.max < 0.01);
    std::vector<mimik_term> mix;
    double worst_one = 0;
    for (uint32_t e = 0; e < mimik_emotion_count(a); ++e) {
        worst_one = std::max(worst_one, test::blended_normal_error(a, {{MIMIK_FIELD_EMOTION, e, 1.0f}}).mean);
        mix.push_back({MIMIK_FIELD_EMOTION, e, 1.0f / 6.0f});
    }
    const test::NormalAngles equal = test::blended_normal_error(a, mix);
    std::vector<mimik_term> frame;
    const uint32_t shapes = mimik_field_count(a, MIMIK_FIELD_BLENDSHAPE);
    for (uint32_t k = 0; k < shapes; ++k) frame.push_back({MIMIK_FIELD_BLENDSHAPE, k, 0.02f});
    const std::pair<const char*, float> clear[6] = {{"eyeBlinkLeft", 0.9f},    {"eyeBlinkRight", 0.85f},
                                                    {"mouthSmileLeft", 0.45f}, {"mouthSmileRight", 0.4f},
                                                    {"jawForward", 0.3f},      {"jawOpen", 0.35f}};
    for (const auto& [name, w] : clear) {
        uint32_t k = 0;
        REQUIRE(mimik_find_field(a, MIMIK_FIELD_BLENDSHAPE, name, &k) == MIMIK_SUCCESS);
        frame[k].weight = w;
    }
    const test::NormalAngles tracker = test::blended_normal_error(a, frame);
    std::printf("  normals: rest max %.4f deg; each emotion at 1 mean <= %.4f deg; equal mix mean %.3f (max %.1f) deg; "
                "tracker frame mean %.3f (max %.1f) deg\n",
                rest.max, worst_one, equal.mean, equal.max, tracker.mean, tracker.max);
    CHECK(worst_one < 0.01);
    CHECK(equal.mean < 1.0);
    CHECK(tracker.mean < 1.0);
    mimik_free(a);
}

// The lids following the gaze (AU 61-64, formats/facs.json gaze_mm; the
// blendshapes eyeLook*): on every head with open eyes the report's lid points
// (midway between the margin's two landmarks, on the skin next to the margin
// the field moves) go the measured way by 0.8 .. 1.2 of what the margin's
// profile gives there (gaze_profile(1/2) = 1.15 times the landmarks' value),
// and an eye's blendshape leaves the other eye still.
void check_gaze(const HeadModel& head, const ExpressionBake& b, const Eigen::Matrix3d& axes) {
    if (head.eyes.empty()) return;
    REQUIRE(b.gaze_names.size() == 4 * head.eyes.size());
    const std::vector<SkinPoint> points = motion_landmarks(head);
    for (int code : {61, 62, 63, 64}) {
        const ActionUnit* au = b.facs.find(code);
        REQUIRE(au != nullptr);
        REQUIRE(au->gazes());
        FieldRecipe r;
        r.muscles = Eigen::VectorXd::Zero(Eigen::Index(b.muscle_names.size()));
        r.gaze_l = r.gaze_r = au->gaze_mm;
        const Eigen::MatrixXd f = b.field(r);
        for (const char* side : {"l", "r"})
            for (int m = 0; m < 2; ++m) {
                const SkinPoint* p = find_point(points, std::string(m == 0 ? "lid_upper_" : "lid_lower_") + side);
                REQUIRE(p != nullptr);
                const Eigen::Vector3d d = axes.transpose() * p->at(head.F, f);
                const Eigen::Vector2d want =
                    gaze_profile(0.5) * Eigen::Vector2d(au->gaze_mm[size_t(2 * m)], au->gaze_mm[size_t(2 * m + 1)]);
                const double along = d.head<2>().dot(want.normalized());
                std::printf("  AU%d %s: (%.2f, %.2f) mm, the margin's middle (%.2f, %.2f)\n", code, p->name.c_str(), d.x(),
                            d.y(), want.x(), want.y());
                CHECK(along > 0.8 * want.norm());
                CHECK(along < 1.2 * want.norm());
                CHECK((d.head<2>() - along * want.normalized()).norm() < 0.3 * want.norm());
            }
    }
    // eyeLookDownLeft: the left eye's lids only
    FieldRecipe r;
    r.muscles = Eigen::VectorXd::Zero(Eigen::Index(b.muscle_names.size()));
    r.gaze_l = b.facs.find(64)->gaze_mm;
    const Eigen::MatrixXd f = b.field(r);
    const double left = find_point(points, "lid_upper_l")->at(head.F, f).norm();
    const double right = find_point(points, "lid_upper_r")->at(head.F, f).norm();
    std::printf("  one eye looking down: left upper lid %.2f mm, right %.3f mm\n", left, right);
    CHECK(right < 0.05 * left);
    // AU 6 / 7 raise the lower lid (formats/facs.json lid_margins, the same
    // unit fields): its lid point rises by 0.8 .. 1.5 of the margin's profile
    // there (the orbicularis also lifts the skin below it).
    for (int code : {6, 7}) {
        const ActionUnit* au = b.facs.find(code);
        REQUIRE(au != nullptr);
        REQUIRE(au->gazes());
        const auto it = std::find(b.au_names.begin(), b.au_names.end(), au->id());
        REQUIRE(it != b.au_names.end());
        const Eigen::MatrixXd& f = b.au_fields[size_t(it - b.au_names.begin())];
        const double want = gaze_profile(0.5) * au->gaze_mm[3];
        for (const char* side : {"l", "r"}) {
            const Eigen::Vector3d lower = axes.transpose() * find_point(points, std::string("lid_lower_") + side)->at(head.F, f);
            const Eigen::Vector3d upper = axes.transpose() * find_point(points, std::string("lid_upper_") + side)->at(head.F, f);
            std::printf("  AU%d lid_lower_%s up %.2f mm (the margin's middle %.2f), lid_upper_%s up %.2f mm\n", code, side,
                        lower.y(), want, side, upper.y());
            CHECK(lower.y() > 0.8 * want);
            CHECK(lower.y() < 1.5 * want);
        }
    }
}

// Triangles of the skin a displacement field turns over (deformed face normal
// against the rest one).
int turned_over(const HeadModel& head, const Eigen::MatrixXd& field) {
    const Eigen::MatrixXd P = head.V + field;
    int n = 0;
    for (Eigen::Index t = 0; t < head.F.rows(); ++t) {
        auto normal = [&](const Eigen::MatrixXd& X) {
            const Eigen::Vector3d a = X.row(head.F(t, 0)).transpose(), b = X.row(head.F(t, 1)).transpose(),
                                  c = X.row(head.F(t, 2)).transpose();
            return Eigen::Vector3d((b - a).cross(c - a));
        };
        if (normal(head.V).dot(normal(P)) <= 0) ++n;
    }
    return n;
}

// The lips' roll (AU 28, bake/eyelid_fields.hpp lip_roll_fields): T28 moves
// the upper lip's margin by formats/facs.json's lip_roll_mm at its middle and
// leaves the lower lip; the vermilion's top (lip_upper, iBUG 52) follows the
// margin in and back, as in the reference face model (ICT-FaceKit's
// mouthRollUpper moves iBUG 52 by (0, -5.5, -6.8) mm); B28 the same for the
// lower lip. No triangle of the skin turns over.
void check_lip_roll(const HeadModel& head, const ExpressionBake& b, const Eigen::Matrix3d& axes) {
    const SkinCut* mouth = mouth_cut(head);
    if (!mouth) return;
    REQUIRE(b.lip_roll_names.size() == 4);
    const ActionUnit* au = b.facs.find(28);
    REQUIRE(au != nullptr);
    REQUIRE(au->rolls_lips());
    const std::vector<SkinPoint> points = motion_landmarks(head);
    // the pair of the cut nearest the middle of the mouth
    const Eigen::RowVector3d mid = mouth->ends.size() == 2
                                       ? Eigen::RowVector3d(0.5 * (head.V.row(mouth->ends[0]) + head.V.row(mouth->ends[1])))
                                       : Eigen::RowVector3d(head.V.row(mouth->pairs[mouth->pairs.size() / 2].first));
    std::pair<int, int> middle = mouth->pairs.front();
    double best = 1e300;
    for (const auto& pr : mouth->pairs) {
        const Eigen::Vector3d d = axes.transpose() * (head.V.row(pr.first) - mid).transpose();
        if (d.x() * d.x() < best) best = d.x() * d.x(), middle = pr;
    }
    for (int lip = 0; lip < 2; ++lip) {
        FieldRecipe r;
        r.muscles = Eigen::VectorXd::Zero(Eigen::Index(b.muscle_names.size()));
        for (size_t k = 0; k < 2; ++k) r.lip_roll[size_t(2 * lip) + k] = au->lip_roll_mm[size_t(2 * lip) + k];
        const Eigen::MatrixXd f = b.field(r);
        const Eigen::Vector3d want(0, au->lip_roll_mm[size_t(2 * lip)], au->lip_roll_mm[size_t(2 * lip + 1)]);
        const Eigen::Vector3d moved = axes.transpose() * f.row(lip == 0 ? middle.first : middle.second).transpose();
        const Eigen::Vector3d other = axes.transpose() * f.row(lip == 0 ? middle.second : middle.first).transpose();
        const SkinPoint* red = find_point(points, lip == 0 ? "lip_upper" : "lip_lower");
        const SkinPoint* still = find_point(points, lip == 0 ? "lip_lower" : "lip_upper");
        REQUIRE(red != nullptr);
        REQUIRE(still != nullptr);
        const Eigen::Vector3d d = axes.transpose() * red->at(head.F, f);
        const Eigen::Vector3d e = axes.transpose() * still->at(head.F, f);
        const int flipped = turned_over(head, f);
        std::printf("  %s28: margin middle (%.2f, %.2f, %.2f) mm (want (0, %.2f, %.2f)), other lip's %.2f mm; "
                    "%s (%.2f, %.2f, %.2f) mm, %s %.2f mm; %d triangles turned over\n",
                    lip == 0 ? "T" : "B", moved.x(), moved.y(), moved.z(), want.y(), want.z(), other.norm(),
                    red->name.c_str(), d.x(), d.y(), d.z(), still->name.c_str(), e.norm(), flipped);
        CHECK((moved - want).norm() < 0.05 * want.norm());  // the middle pair sits at s = 1/2 within a node
        CHECK(other.norm() == 0.0);
        // the vermilion follows the margin back (22-61 % of its depth on the three heads)
        CHECK(d.z() < -0.15 * std::abs(want.z()));
        CHECK(d.norm() < want.norm());
        CHECK(e.norm() < 0.25 * d.norm());
        CHECK(flipped == 0);
    }
    // ARKit's mouthRollUpper is T28 alone: the baked blendshape's recipe rolls the upper lip only
    const BlendshapeRecipes shapes = blendshape_recipes(default_blendshapes(), b);
    for (const BlendshapeRecipe& s : shapes.shapes)
        if (s.name == "mouthRollUpper" || s.name == "mouthRollLower") {
            const bool upper = s.name == "mouthRollUpper";
            CHECK(s.recipe.lip_roll[upper ? 0 : 2] == au->lip_roll_mm[upper ? 0 : 2]);
            CHECK(s.recipe.lip_roll[upper ? 2 : 0] == 0.0);
        }
    CHECK(std::none_of(shapes.skipped.begin(), shapes.skipped.end(),
                       [](const std::string& line) { return line.rfind("mouthRoll", 0) == 0; }));
}

// The puff (AU 34, bake/cheek_puff.hpp): air in the closed mouth pushes the
// lips forward and the cheeks out, the same on both sides; the lips stay
// sealed and no triangle turns over. The reference face model's cheekPuff
// moves the mouth corners 14.05 mm (13.7 forward) and the jaw contour at the
// mouth's level (iBUG 13 / 5) 6.5 mm (out and forward).
void check_puff(const HeadModel& head, const ExpressionBake& b, const Eigen::Matrix3d& axes) {
    if (!mouth_cut(head)) return;
    REQUIRE(b.puff.baked());
    const Eigen::MatrixXd& f = b.puff.field;
    CHECK(f.rowwise().norm().maxCoeff() == doctest::Approx(b.puff.reference).epsilon(1e-9));
    auto nearest = [&](const Eigen::Vector3d& p) {
        Eigen::Index best = 0;
        (head.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
        return best;
    };
    double corner[2], cheek[2];
    for (int side = 0; side < 2; ++side) {
        const char* s = side == 0 ? "l" : "r";
        const double out = side == 0 ? 1.0 : -1.0;  // +x is the subject's left
        const Eigen::Vector3d m =
            axes.transpose() * f.row(nearest(head.landmarks.at(std::string("mouth_corner_") + s))).transpose();
        // the cheek: at the mouth's level, midway in x between the mouth corner
        // and the buccinator's origin (the raphe, the vestibule's lateral end), the
        // skin node in front
        Eigen::Vector3d raphe = Eigen::Vector3d::Zero();
        for (const PlacedMuscle& mu : b.muscles)
            if (mu.name == std::string("buccinator_") + s) raphe = mu.origin;
        const Eigen::Vector3d c = 0.5 * (head.landmarks.at("mouth_corner_l") + head.landmarks.at("mouth_corner_r"));
        const double x = 0.5 * (axes.col(0).dot(raphe - c) + axes.col(0).dot(head.landmarks.at(std::string("mouth_corner_") + s) - c));
        Eigen::Index front = -1;
        for (Eigen::Index v = 0; v < head.V.rows(); ++v) {
            const Eigen::Vector3d p = axes.transpose() * (head.V.row(v).transpose() - c);
            if (std::hypot(p.x() - x, p.y()) < 3.0 && (front < 0 || p.z() > axes.col(2).dot(head.V.row(front).transpose() - c)))
                front = v;
        }
        REQUIRE(front >= 0);
        const Eigen::Vector3d k = axes.transpose() * f.row(front).transpose();
        std::printf("  AU34 puff: mouth corner %s (%+.2f, %+.2f, %+.2f) mm, cheek (%+.2f, %+.2f, %+.2f) mm\n", s, m.x(),
                    m.y(), m.z(), k.x(), k.y(), k.z());
        CHECK(m.z() > 0.2 * b.puff.reference);  // the lips pushed forward
        CHECK(out * k.x() + k.z() > 0.1 * b.puff.reference);  // the cheek pushed out
        corner[side] = m.norm();
        cheek[side] = k.norm();
    }
    CHECK(std::abs(corner[0] - corner[1]) < 0.25 * std::max(corner[0], corner[1]));
    CHECK(std::abs(cheek[0] - cheek[1]) < 0.25 * std::max(cheek[0], cheek[1]));
    CHECK(lip_crossing_mm(head, f) < kLipCrossingToleranceMm);
    CHECK(lip_gap_mm(head, f) < 0.1);
    const int flipped = turned_over(head, f);
    std::printf("  AU34 puff: %d triangles turned over, lip gap %.3f mm\n", flipped, lip_gap_mm(head, f));
    CHECK(flipped == 0);
}

// The mouth's pocket (bake/inner_surfaces.hpp) is one consistently oriented
// sheet: every edge two pocket triangles share is walked in opposite
// directions by them. A fold (a cross-section thrown sideways by a tilted skin
// normal at the philtrum, as the pocket once was on the ICT head) turns a
// triangle over, its neighbours walk the shared edge the same way, and a
// renderer that culls back faces shows the background through the mouth.
void check_mouth_pocket(const HeadModel& head) {
    const InnerSurfaces inner = inner_surfaces(head);
    REQUIRE(inner.pocket_vertices > 0);
    std::map<std::pair<int, int>, int> walked;  // directed edge -> times
    int triangles = 0;
    for (Eigen::Index f = 0; f < inner.F.rows(); ++f) {
        if (inner.F.row(f).maxCoeff() >= inner.pocket_vertices) continue;
        ++triangles;
        for (int k = 0; k < 3; ++k) ++walked[{inner.F(f, k), inner.F(f, (k + 1) % 3)}];
    }
    int same_way = 0;
    for (const auto& [edge, times] : walked)
        if (times > 1 || (edge.first > edge.second && walked.count({edge.second, edge.first}) &&
                          walked.at({edge.second, edge.first}) > 1))
            ++same_way;
    std::printf("  mouth pocket: %d triangles, %d edges walked the same way by two\n", triangles, same_way);
    CHECK(triangles > 0);
    CHECK(same_way == 0);
}

// The crown's cap (bake/inner_surfaces.hpp) closes the top of the head: no
// skin border above the brows is left open, every border edge of the cap is
// a skin border edge walked the other way (skin and cap are one consistently
// oriented surface there, so a renderer culling back faces sees the cap from
// outside), and the cap rises above its rim, by less than the rim is wide.
// Edges are compared by their end points' positions (1e-6 mm), so the seam's
// two copies of a node count as one.
void check_crown(const HeadModel& head) {
    const InnerSurfaces inner = inner_surfaces(head);
    REQUIRE(inner.crown_vertices > 0);
    const Eigen::Index first = inner.V.rows() - inner.crown_vertices;
    const Eigen::Vector3d up = make_template_frame(head.landmarks, head.source).axes.col(1);
    double brow_top = -1e300;
    for (const auto& [name, p] : head.landmarks)
        if (name.rfind("brow", 0) == 0) brow_top = std::max(brow_top, up.dot(p));
    using Point = std::array<long long, 3>;
    using Edge = std::pair<Point, Point>;  // directed, as a triangle walks it
    auto at = [](const Eigen::Vector3d& p) {
        return Point{std::llround(p.x() * 1e6), std::llround(p.y() * 1e6), std::llround(p.z() * 1e6)};
    };
    auto position = [](const Point& p) -> Eigen::Vector3d { return Eigen::Vector3d(double(p[0]), double(p[1]), double(p[2])) * 1e-6; };
    // The border edges (walked once, never back) of the triangles with all corners >= from.
    auto border = [&](const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index from) {
        std::map<Edge, int> walked;
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
            if (F.row(f).minCoeff() < from) continue;
            for (int k = 0; k < 3; ++k) {
                const Point a = at(V.row(F(f, k)).transpose()), b = at(V.row(F(f, (k + 1) % 3)).transpose());
                if (a != b) ++walked[{a, b}];
            }
        }
        std::set<Edge> out;
        for (const auto& [e, n] : walked)
            if (n == 1 && !walked.count({e.second, e.first})) out.insert(e);
        return out;
    };
    const std::set<Edge> skin = border(head.V, head.F, 0), cap = border(inner.V, inner.F, first);
    int open = 0, cap_not_skin = 0;
    for (const Edge& e : skin)
        if (up.dot(position(e.first)) > brow_top && up.dot(position(e.second)) > brow_top &&
            !cap.count({e.second, e.first}))
            ++open;
    double rim_low = 1e300, rim_high = -1e300, rim_wide = 0, top = -1e300;
    for (const Edge& e : cap) {
        if (!skin.count({e.second, e.first})) ++cap_not_skin;
        rim_low = std::min(rim_low, up.dot(position(e.first)));
        rim_high = std::max(rim_high, up.dot(position(e.first)));
        for (const Edge& g : cap) {
            const Eigen::Vector3d d = position(e.first) - position(g.first);
            rim_wide = std::max(rim_wide, (d - up.dot(d) * up).norm());
        }
    }
    for (Eigen::Index v = first; v < inner.V.rows(); ++v) top = std::max(top, up.dot(inner.V.row(v).transpose()));
    std::printf("  crown cap: %d vertices, %zu rim edges at %.1f .. %.1f mm up, %.1f mm wide, its top %.1f mm above "
                "the rim's; %d skin border edges above the brows left open, %d cap border edges not on the skin's "
                "border the other way\n",
                inner.crown_vertices, cap.size(), rim_low, rim_high, rim_wide, top - rim_high, open, cap_not_skin);
    CHECK(open == 0);
    CHECK(cap_not_skin == 0);
    CHECK(top > rim_high);
    CHECK(top - rim_high < rim_wide);
}

// The written asset's field of this kind and name; fails the test without it.
const AssetField& asset_field(const MimikAsset& a, mimik_field_kind kind, const std::string& name) {
    for (const AssetField& f : a.fields)
        if (f.kind == kind && f.name == name) return f;
    FAIL("no field " << name);
    return a.fields.front();
}

// The teeth and the tongue behind the lips (bake/inner_surfaces.hpp), as the
// written asset moves them: the upper teeth stay in every field; the lower
// teeth and the tongue move as the mandible, exactly (to float precision) its
// rotation in the jaw field; no field of a muscle alone moves them.
void check_teeth(const HeadModel& head, const ExpressionBake& b) {
    if (!b.has_jaw || !mouth_cut(head)) return;
    const InnerSurfaces inner = inner_surfaces(head);
    std::printf("  teeth %d vertices, tongue %d\n", inner.teeth_vertices, inner.tongue_vertices);
    REQUIRE(inner.teeth_vertices > 0);
    REQUIRE(inner.tongue_vertices > 0);
    AssetOptions ao;
    ao.keep_force_fields = false;
    const MimikAsset a = to_asset(head, b, ao);
    const Eigen::Index first = a.V.rows() - inner.V.rows() + inner.pocket_vertices;
    const Eigen::Index upper = inner.teeth_vertices / 2, count = inner.teeth_vertices + inner.tongue_vertices;
    auto field = [&](mimik_field_kind kind, const std::string& name) -> const AssetField& {
        return asset_field(a, kind, name);
    };
    const AssetField& jaw = field(MIMIK_FIELD_MUSCLE, "jaw");
    double upper_moves = 0, off_rotation = 0, lower_moves = 0;
    for (Eigen::Index v = first; v < first + count; ++v) {
        const Eigen::Vector3d p = a.V.row(v).cast<double>().transpose();
        const Eigen::Vector3d d = jaw.values.row(v).cast<double>().transpose();
        if (v < first + upper) {
            upper_moves = std::max(upper_moves, d.norm());
        } else {
            const Eigen::Vector3d want = rotate_about_jaw_axis(b.jaw_axis, p, b.jaw_axis.reference_deg) - p;
            off_rotation = std::max(off_rotation, (d - want).norm());
            lower_moves = std::max(lower_moves, d.norm());
        }
    }
    std::printf("  jaw at %.1f deg: upper teeth %.2g mm, lower teeth and tongue up to %.2f mm, %.2g mm off the "
                "mandible's rotation\n",
                b.jaw_axis.reference_deg, upper_moves, lower_moves, off_rotation);
    CHECK(upper_moves == 0.0);
    CHECK(lower_moves > 1.0);
    CHECK(off_rotation < 1e-4);
    for (const char* still : {"AU12", "AU10"})
        CHECK(field(MIMIK_FIELD_ACTION_UNIT, still).values.middleRows(first, count).cwiseAbs().maxCoeff() == 0.0f);
    // AU 26 turns the lower teeth by its angle
    const AssetField& au26 = field(MIMIK_FIELD_ACTION_UNIT, "AU26");
    const Eigen::Vector3d p = a.V.row(first + count - 1).cast<double>().transpose();
    const double deg = b.facs.find(26)->jaw_deg;
    CHECK((au26.values.row(first + count - 1).cast<double>().transpose() -
           (deg / b.jaw_axis.reference_deg) * (rotate_about_jaw_axis(b.jaw_axis, p, b.jaw_axis.reference_deg) - p))
              .norm() < 1e-4);
}

// The tongue shown (AU 19; ARKit tongueOut = AU 19 + 26): the written asset
// moves the tongue's vertices out of the mouth, no skin; its tip passes the
// lips' contact line by the FACS table's tongue_out_mm at the mid-line; with
// the jaw dropped (tongueOut) the shown tongue lies over the lower lip, not
// through it; none of its triangles turns over; no other field shows it.
void check_tongue(const HeadModel& head, const ExpressionBake& b, const Eigen::Matrix3d& axes) {
    if (!mouth_cut(head)) return;
    REQUIRE(b.tongue_reference > 0);
    AssetOptions ao;
    ao.keep_force_fields = false;
    ao.normal_deltas = false;
    ao.blendshapes = blendshape_recipes(default_blendshapes(), b);
    const MimikAsset a = to_asset(head, b, ao);
    TongueShow show;
    show.out_mm = b.tongue_reference;
    show.lift_mm = b.tongue_lift_mm;
    const InnerSurfaces inner = inner_surfaces(head, show);
    REQUIRE(inner.tongue_out.rows() == inner.V.rows());
    const Eigen::Index ns = a.V.rows() - inner.V.rows();
    const Eigen::Index first = inner.pocket_vertices + inner.teeth_vertices, count = inner.tongue_vertices;
    auto field = [&](mimik_field_kind kind, const std::string& name) -> const AssetField& {
        return asset_field(a, kind, name);
    };
    const AssetField& au19 = field(MIMIK_FIELD_ACTION_UNIT, "AU19");
    const AssetField& unit = field(MIMIK_FIELD_MUSCLE, "tongue");
    const AssetField& shape = field(MIMIK_FIELD_BLENDSHAPE, "tongueOut");
    // no skin moves in AU 19; it is its unit field
    CHECK(au19.values.topRows(ns).cwiseAbs().maxCoeff() == 0.0f);
    CHECK((au19.values - unit.values).cwiseAbs().maxCoeff() == 0.0f);
    // the contact line's front at the mid-line, and the lower lip's margin there
    const Eigen::Vector3d lat = axes.col(0), up = axes.col(1), fwd = axes.col(2);
    const SkinCut* mouth = nullptr;
    for (const SkinCut& c : head.cuts)
        if (c.name == "mouth") mouth = &c;
    REQUIRE(mouth);
    const Eigen::Vector3d centre = 0.5 * (head.V.row(mouth->ends[0]) + head.V.row(mouth->ends[1])).transpose();
    std::pair<int, int> mid = mouth->pairs.front();
    for (const auto& pr : mouth->pairs)
        if (std::abs(lat.dot(head.V.row(pr.second).transpose() - centre)) <
            std::abs(lat.dot(head.V.row(mid.second).transpose() - centre)))
            mid = pr;
    const double z0 = fwd.dot(head.V.row(mid.first).transpose() - centre);
    const BlendshapeRecipe* tongue_out = nullptr;
    for (const BlendshapeRecipe& r : ao.blendshapes.shapes)
        if (r.name == "tongueOut") tongue_out = &r;
    REQUIRE(tongue_out);
    const Eigen::Vector3d lip = head.V.row(mid.second).transpose() + b.field(tongue_out->recipe).row(mid.second).transpose();
    double tip = -1e9, tip_shown = -1e9, over_lip = 1e9;
    int above = 0;
    for (Eigen::Index v = ns + first; v < ns + first + count; ++v) {
        const Eigen::Vector3d p = a.V.row(v).cast<double>().transpose();
        tip = std::max(tip, fwd.dot(p + au19.values.row(v).cast<double>().transpose() - centre) - z0);
        const Eigen::Vector3d q = p + shape.values.row(v).cast<double>().transpose();
        tip_shown = std::max(tip_shown, fwd.dot(q - lip));
        // the dorsum's height over the lower lip's margin where it passes above
        // it (within 4 mm ahead or behind: the tongue's rows there are about
        // that far apart, and a window of 2 mm once held none of them)
        if (std::abs(fwd.dot(q - lip)) < 4.0 && std::abs(lat.dot(q - lip)) < 5.0) {
            over_lip = std::min(over_lip, up.dot(q - lip));
            ++above;
        }
    }
    // no triangle of the tongue turns over when shown
    int flips = 0, tongue_tris = 0;
    for (Eigen::Index f = 0; f < inner.F.rows(); ++f) {
        if (inner.F(f, 0) < first || inner.F(f, 0) >= first + count) continue;
        ++tongue_tris;
        Eigen::Vector3d p[3], q[3];
        for (int k = 0; k < 3; ++k) {
            p[k] = inner.V.row(inner.F(f, k)).transpose();
            q[k] = p[k] + inner.tongue_out.row(inner.F(f, k)).transpose();
        }
        if ((p[1] - p[0]).cross(p[2] - p[0]).dot((q[1] - q[0]).cross(q[2] - q[0])) <= 0) ++flips;
    }
    std::printf("  tongue shown (AU 19, %.1f mm): tip %.2f mm past the contact line; tongueOut (AU 19 + 26): tip "
                "%.2f mm ahead of the lower lip's margin, the dorsum %.2f mm above it; %d of %d triangles turned over\n",
                b.tongue_reference, tip, tip_shown, over_lip, flips, tongue_tris);
    CHECK(std::abs(tip - b.tongue_reference) < 0.5);
    CHECK(tip_shown > 0.5 * b.tongue_reference);
    CHECK(above > 0);
    CHECK(over_lip > 0.0);
    CHECK(flips == 0);
    // no other unit shows the tongue: the AU 26 field moves it as the mandible only
    for (const char* still : {"AU12", "AU10", "AU28"})
        CHECK(field(MIMIK_FIELD_ACTION_UNIT, still).values.middleRows(ns + first, count).cwiseAbs().maxCoeff() == 0.0f);
}

// The eye openings' borders and the mouth cut at rest
// (surface/smooth_opening_borders.hpp): every margin node and cut node within a
// quarter of a ray row of the smooth fit through its neighbours in (u, v) (a step of one row on the grid leaves a node a third of
// a row off it, the grid's stair corner more), printed with the largest turn
// and the 3D figure;
// no triangle turned over: positive (u, v) area, and a 3D normal on the outer
// side of the scan's ray (u = r_ref theta: the ray's direction (sin, 0, cos)),
// as every triangle of ray hits counter-clockwise in (u, v) has.
void check_eye_borders(const HeadModel& head) {
    // The row spacing: the smallest step in v between the nodes off the margins
    // (grid nodes, v = y0 + row dy).
    std::vector<uint8_t> margin(size_t(head.V.rows()), 0);
    for (const LidOpening& eye : head.eyes)
        for (const std::vector<int>* m : {&eye.upper, &eye.lower})
            for (int v : *m) margin[size_t(v)] = 1;
    // the mouth cut's nodes from corner to corner (lower copies), smoothed as
    // the margins are
    std::vector<int> mouth;
    for (const SkinCut& c : head.cuts)
        if (c.name == "mouth" && c.ends.size() == 2) {
            mouth = cut_border(c, false);
            for (const auto& pair : c.pairs) margin[size_t(pair.first)] = margin[size_t(pair.second)] = 1;
        }
    std::vector<double> vs;
    for (int i = 0; i < head.face_nodes; ++i)
        if (!margin[size_t(i)]) vs.push_back(head.UV(i, 1));
    std::sort(vs.begin(), vs.end());
    double dy = 0;
    for (size_t i = 1; i < vs.size(); ++i)
        if (vs[i] - vs[i - 1] > 1e-6 && (dy == 0 || vs[i] - vs[i - 1] < dy)) dy = vs[i] - vs[i - 1];
    REQUIRE(dy > 0);
    for (const LidOpening& eye : head.eyes)
        for (const std::vector<int>* m : {&eye.upper, &eye.lower}) {
            const BorderSmoothness b = border_smoothness(head.V, head.UV, *m);
            std::printf("  %s %s margin: %zu nodes, largest turn %.1f deg, node off the smooth fit through its "
                        "neighbours at most %.2f mm (%.2f mm in (u, v); row %.2f mm)\n",
                        eye.name.c_str(), m == &eye.upper ? "upper" : "lower", m->size(), b.turn_deg, b.deviation_mm,
                        b.deviation_uv_mm, dy);
            CAPTURE(eye.name);
            CHECK(b.deviation_uv_mm < dy / 4);
        }
    if (mouth.size() > 2) {
        const BorderSmoothness b = border_smoothness(head.V, head.UV, mouth);
        std::printf("  mouth cut: %zu nodes, largest turn %.1f deg, node off the smooth fit through its neighbours at "
                    "most %.2f mm (%.2f mm in (u, v))\n",
                    mouth.size(), b.turn_deg, b.deviation_mm, b.deviation_uv_mm);
        CHECK(b.deviation_uv_mm < dy / 4);
    }
    int turned = 0;
    for (Eigen::Index t = 0; t < head.F.rows(); ++t) {
        const Eigen::Vector3d a = head.V.row(head.F(t, 0)).transpose(), b = head.V.row(head.F(t, 1)).transpose(),
                              c = head.V.row(head.F(t, 2)).transpose();
        const Eigen::Vector2d p = head.UV.row(head.F(t, 0)).transpose(), q = head.UV.row(head.F(t, 1)).transpose(),
                              r = head.UV.row(head.F(t, 2)).transpose();
        const double uv_area = (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
        const double theta = (p.x() + q.x() + r.x()) / (3 * head.r_ref);
        const Eigen::Vector3d ray(std::sin(theta), 0, std::cos(theta));
        if (!(uv_area > 0) || !((b - a).cross(c - a).dot(ray) > 0)) ++turned;
    }
    std::printf("  rest: %d of %ld triangles turned over\n", turned, long(head.F.rows()));
    CHECK(turned == 0);
}

// The lids' boundary motions (bake/eyelid_fields.hpp: the closures and the
// gaze units) are driven by the margins alone: a node off the margins moving
// further than the margins' largest motion is an element that gave way (the
// symptom of a sliver at a margin: 94 mm on james).
void check_lid_fields(const HeadModel& head, const ExpressionBake& b) {
    std::vector<uint8_t> margin(size_t(head.V.rows()), 0);
    for (const LidOpening& eye : head.eyes)
        for (const std::vector<int>* m : {&eye.upper, &eye.lower})
            for (int v : *m) margin[size_t(v)] = 1;
    auto check = [&](const std::string& name, const Eigen::MatrixXd& f) {
        double on = 0, off = 0;
        for (Eigen::Index i = 0; i < f.rows(); ++i) {
            double& largest = margin[size_t(i)] ? on : off;
            largest = std::max(largest, f.row(i).norm());
        }
        std::printf("  %s: margins move up to %.2f mm, the rest up to %.2f mm\n", name.c_str(), on, off);
        CAPTURE(name);
        CHECK(off <= on);
    };
    for (size_t i = 0; i < b.lid_fields.size(); ++i) check(b.lid_names[i], b.lid_fields[i]);
    for (size_t i = 0; i < b.gaze_fields.size(); ++i) check(b.gaze_names[i], b.gaze_fields[i]);
}

ExpressionBake bake_and_check(const HeadModel& head, double min_corner_mm, double max_corner_mm,
                              double min_chin_follow = 0.9, double max_lid_travel_mm = 0,
                              bool opening_in_range = true) {
    const auto t0 = std::chrono::steady_clock::now();
    const ExpressionBake b = bake_expressions(head);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double worst = 0;
    for (double r : b.residuals) worst = std::max(worst, r);
    std::printf("%s: %ld nodes, %ld unknowns, %zu loads, factorisation %.2f s, block solve %.2f s, "
                "bake %.2f s, max residual %.2e (%s)\n",
                head.source.c_str(), b.stats.nodes, b.stats.unknowns, b.residuals.size(),
                b.stats.factorization_seconds, b.stats.solve_seconds, s, worst, b.stats.backend.c_str());
    CHECK(worst < 1e-8);
    // Rigid nodes off the mandible and the lid margins (moved by the lids' own
    // motion, bake/eyelid_fields.hpp) never move.
    std::vector<uint8_t> lid(size_t(head.V.rows()), 0);
    for (const LidOpening& eye : head.eyes)
        for (const std::vector<int>* margin : {&eye.upper, &eye.lower})
            for (int v : *margin) lid[size_t(v)] = 1;
    double rigid = 0;
    for (const Eigen::MatrixXd& f : b.emotion_fields)
        for (int i = 0; i < f.rows(); ++i)
            if (head.rigid[size_t(i)] && head.bone(i) != 2 && !lid[size_t(i)]) rigid = std::max(rigid, f.row(i).norm());
    CHECK(rigid == 0.0);
    // The rings sit where they close: each orbicularis oculi's centre inside its
    // own ring around its eye, the oris's around the mouth (a centre taken through
    // an opening to the back of the head once left the lids without their muscle).
    for (const PlacedMuscle& m : b.muscles) {
        if (m.type != MuscleType::Sphincter) continue;
        const bool eye = m.name.find("oculi") != std::string::npos;
        const char* at = m.name.back() == 'l' ? "eye_center_l" : "eye_center_r";
        if (eye ? !head.landmarks.count(at) : !head.landmarks.count("lip_upper") || !head.landmarks.count("lip_lower"))
            continue;
        const Eigen::Vector3d where = eye ? head.landmarks.at(at)
                                          : Eigen::Vector3d(0.5 * (head.landmarks.at("lip_upper") + head.landmarks.at("lip_lower")));
        CAPTURE(m.name);
        CHECK((m.centre - where).norm() < m.semi_axes_mm.x());
    }
    check_eye_borders(head);
    check_lid_fields(head, b);
    const Eigen::Matrix3d axes = make_template_frame(head.landmarks, head.source).axes;
    test::check_emotion_directions(head, b, axes, min_corner_mm, max_corner_mm);
    check_measured_motion(head, b, min_chin_follow, max_lid_travel_mm, opening_in_range);
    check_jaw_moves(head, b, axes);
    check_file_normals(head, b);
    check_mouth_pocket(head);
    check_crown(head);
    check_teeth(head, b);
    check_gaze(head, b, axes);
    check_lip_roll(head, b, axes);
    check_puff(head, b, axes);
    check_tongue(head, b, axes);
    return b;
}

}  // namespace

TEST_CASE("heads: the phantom") { bake_and_check(test::phantom_head(), 3.0, 15.0); }

TEST_CASE("heads: the real scan james") {
    HeadModel head;
    std::string why;
    if (!test::james_head(head, &why)) {
        MESSAGE("SKIP: " << why);
        return;
    }
    bake_and_check(head, 3.0, 15.0);
}

// A head the force table was never fitted on: it passes the checks every head
// passes (the smile inside the spontaneous range, the brow raise and the frown
// inside Jorge's, the blink, the opening); the lid's travel and the chin's
// follow are regression bounds (below).
TEST_CASE("heads: the ICT-FaceKit head, not calibrated on") {
    HeadModel head;
    std::string why;
    if (!test::ict_head(head, &why)) {
        MESSAGE("SKIP: " << why);
        return;
    }
    // Bounds, not aims (docs/muscles.md, not right yet): the lids meet, but the
    // upper one travels 11.9 / 11.9 mm against Jorge's 6.9 .. 11.3: this head's
    // fissure is a hole onto its eye sockets, 12.0 mm between its margins (the
    // hole's border, smoothed on the 1.5 mm ray grid; its detected landmarks'
    // contours: 8.8 / 8.7 mm; both printed), and closing spans it. Its
    // condyles, placed from the template (no tragus landmarks), lie 105.5 mm
    // from the lower lip (the phantom's CT 96.8, james 95.9), so AU 27's 33
    // degrees open its lips 59.8 mm, past the measured 58.7: the bone's chord
    // bounds it instead.
    const ExpressionBake b = bake_and_check(head, 3.0, 15.0, 0.9, 12.5, false);
    // The fissure between the landmarks' contours (iBUG 37/38 over 41/40 and
    // 43/44 over 47/46), for the lid gap at rest printed above.
    for (const auto& [a, b2, c, d] : {std::array<const char*, 4>{"ibug_37", "ibug_38", "ibug_41", "ibug_40"},
                                      std::array<const char*, 4>{"ibug_43", "ibug_44", "ibug_47", "ibug_46"}})
        if (head.landmarks.count(a) && head.landmarks.count(b2) && head.landmarks.count(c) && head.landmarks.count(d))
            std::printf("  landmark fissure %s-%s over %s-%s: %.1f mm\n", a, b2, c, d,
                        (0.5 * (head.landmarks.at(a) + head.landmarks.at(b2)) - 0.5 * (head.landmarks.at(c) + head.landmarks.at(d))).norm());
}

// formats/muscles.json's forces per width are the calibration's fit (run
// build/tests/bake/mimik-calibrate-forces --write after changing the muscles,
// the FACS table, the tissue or the measurements).
TEST_CASE("heads: the muscle force table is the calibration's fit") {
    HeadModel phantom = test::phantom_head(), james;
    std::vector<const HeadModel*> heads = {&phantom};
    std::string why;
    if (test::james_head(james, &why)) heads.push_back(&james);
    else MESSAGE("calibrating on the phantom alone: " << why);
    std::vector<ExpressionBake> bakes;
    for (const HeadModel* h : heads) bakes.push_back(bake_expressions(*h));
    std::vector<const ExpressionBake*> bp;
    for (const ExpressionBake& b : bakes) bp.push_back(&b);
    const ForceCalibration c = calibrate_forces(heads, bp, default_facial_motion());
    std::printf("%s", calibration_text(c).c_str());
    if (heads.size() < 2) return;  // the table was fitted on both heads
    for (const ForceGroupFit& g : c.groups) {
        INFO(g.movement << ": shipped " << g.current << ", fitted " << g.fitted);
        CHECK(std::abs(g.fitted / g.current - 1) < 0.01);
    }
    CHECK(std::abs(c.default_fitted / c.default_current - 1) < 0.01);
}
