// The linear and sphincter muscle models against hand-computed values, and the
// template / FACS / emotion data files and their validation.
#include <doctest/doctest.h>

#include "flat_muscles.hpp"
#include "core/error.hpp"
#include "core/json_file.hpp"
#include "muscles/emotion_set.hpp"
#include "muscles/facs_table.hpp"
#include "muscles/linear_muscle.hpp"
#include "muscles/muscle_template.hpp"
#include "muscles/sphincter_muscle.hpp"

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

using namespace mimik;

namespace {

std::string temp_file(const std::string& name, const std::string& text) {
    const std::string path = "/tmp/mimik_muscles_" + std::to_string(getpid()) + "_" + name;
    std::ofstream(path) << text;
    return path;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        CHECK(e.kind() == ErrorKind::Input);
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST_CASE("Theta1 (Koch et al. 1998) at points worked out by hand") {
    // sin(pi/2 t) + 1/8 (sin(2 pi t - pi/2) + 1), t = epsilon^kappa
    CHECK(linear_theta1(0.5, 1.0) == doctest::Approx(std::sqrt(2.0) / 2 + 0.25).epsilon(1e-15));
    CHECK(linear_theta1(1.0, 1.0) == doctest::Approx(1.0).epsilon(1e-15));  // 1 + 1/8 (-1 + 1)
    CHECK(linear_theta1(0.0, 1.0) == 0.0);                                   // 0 + 1/8 (-1 + 1)
    // kappa = 2: t = 1/4, sin(pi/8) + 1/8 (sin(0) + 1)
    CHECK(linear_theta1(0.5, 2.0) == doctest::Approx(std::sin(M_PI / 8) + 0.125).epsilon(1e-15));
    // kappa = 1/2 at epsilon = 1/4: t = 1/2 as for kappa = 1 at 1/2 (smaller kappa spreads the pull)
    CHECK(linear_theta1(0.25, 0.5) == doctest::Approx(linear_theta1(0.5, 1.0)).epsilon(1e-15));
    CHECK(linear_theta1(0.4, 1.0) == doctest::Approx(0.8139123765893416).epsilon(1e-14));
    // Outside the fibre (behind the origin, beyond the insertion): no influence.
    CHECK(linear_theta1(-0.01, 1.0) == 0.0);
    CHECK(linear_theta1(1.01, 1.0) == 0.0);
}

TEST_CASE("Theta2 (Koch et al. 1998) at points worked out by hand") {
    // 1/2 (cos(pi gamma^1.8) + 1), the paper's exponent written out here, not
    // read from the code's constant.
    CHECK(linear_theta2(0.0) == 1.0);
    CHECK(linear_theta2(0.5) == doctest::Approx(0.5 * (std::cos(M_PI * std::pow(0.5, 1.8)) + 1)).epsilon(1e-15));
    CHECK(linear_theta2(0.5) == doctest::Approx(0.8099482313452906).epsilon(1e-14));
    CHECK(linear_theta2(0.25) == doctest::Approx(0.9833124302834976).epsilon(1e-14));
    CHECK(linear_theta2(0.999999) < 1e-10);  // meets 0 at the width
    CHECK(linear_theta2(1.0) == 0.0);         // outside the width: no influence
    CHECK(linear_theta2(3.0) == 0.0);
}

TEST_CASE("linear muscle terms by hand: the depth below the skin does not count") {
    PlacedMuscle m;
    m.origin = {0, 0, 0};             // m_U
    m.insertion = {10, 0, 0};         // m_A
    m.insertion_normal = {0, 0, 1};   // n_A, out of the skin
    m.origin_normal = {0, 0, 1};      // out of the bone: n_U = (0, 0, -1)
    m.width_mm = 6;
    m.kappa = 1;
    // A skin point 4 mm along the fibre from the origin, 3 mm to the side and 5 mm above it.
    const LinearMuscleTerms t = linear_muscle_terms(m, {4, 3, 5}, {0, 0, 1});
    CHECK(t.length_mm == doctest::Approx(10));
    CHECK(t.m.isApprox(Eigen::Vector3d(-1, 0, 0)));  // toward the origin
    CHECK(t.n.isApprox(Eigen::Vector3d(0, 0, -1)));  // (n_U - n_A) / |n_U - n_A|
    CHECK(t.rho_mm == doctest::Approx(4));          // (m_U - x) . m
    CHECK(t.p.isApprox(Eigen::Vector3d(0, 3, 5)));   // perpendicular to m
    CHECK(t.omega_mm == doctest::Approx(3));        // the 5 mm of depth projected out
    CHECK(t.epsilon == doctest::Approx(0.4));
    CHECK(t.gamma == doctest::Approx(0.5));
    CHECK(t.theta1 == doctest::Approx(0.8139123765893416));
    CHECK(t.theta2 == doctest::Approx(0.8099482313452906));
    CHECK(t.facing);
    CHECK_FALSE(linear_muscle_terms(m, {4, 3, 5}, {0, 0, -1}).facing);  // skin on the far side
    CHECK(linear_muscle_terms(m, {4, 7, 0}, {0, 0, 1}).theta2 == 0.0);     // beyond the width
    CHECK(linear_muscle_terms(m, {-1, 0, 0}, {0, 0, 1}).theta1 == 0.0);    // behind the origin
}

TEST_CASE("linear muscle loads: the paper's profile, adding up to the muscle's force") {
    const PlacedMuscle m = flat_linear_muscle();
    // A 1 mm grid of skin nodes over the muscle, one of them held.
    std::vector<Eigen::Vector3d> pts;
    for (int i = -5; i <= 35; ++i)
        for (int j = -12; j <= 12; ++j) pts.push_back({double(i), double(j), 0.0});
    Eigen::MatrixXd V(Eigen::Index(pts.size()), 3);
    for (size_t k = 0; k < pts.size(); ++k) V.row(Eigen::Index(k)) = pts[k].transpose();
    SkinGeometry g;
    g.normals = Eigen::MatrixXd::Zero(V.rows(), 3);
    g.normals.col(2).setOnes();
    g.areas = Eigen::VectorXd::Ones(V.rows());
    std::vector<uint8_t> held(pts.size(), 0);
    held[300] = 1;
    const Eigen::MatrixXd f = linear_muscle_force(m, V, g, held);
    const Eigen::Vector3d pull = (m.origin - m.insertion).normalized();
    const Eigen::Vector3d total = f.colwise().sum().transpose();
    CHECK((total - 3.0 * pull).norm() < 1e-12);  // sum f_i = F_j m
    CHECK(f.row(300).norm() == 0.0);
    // Every load is along m, in proportion to Theta1 Theta2 A_i.
    const Eigen::VectorXd w = linear_muscle_weights(m, V, g, held);
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        CHECK((f.row(i).transpose() - 3.0 * w(i) / w.sum() * pull).norm() < 1e-14);
        const LinearMuscleTerms t = linear_muscle_terms(m, V.row(i).transpose(), g.normals.row(i).transpose());
        if (!held[size_t(i)]) CHECK(w(i) == doctest::Approx(t.theta1 * t.theta2));
    }
}

TEST_CASE("sphincter terms by hand; each half presses toward the other with twice the ring's tension") {
    const PlacedMuscle m = flat_ring();
    const SphincterTerms t = sphincter_terms(m, {10, 5, 0}, {0, 0, 1});
    CHECK(t.u_mm == doctest::Approx(10));
    CHECK(t.v_mm == doctest::Approx(5));
    CHECK(t.r == doctest::Approx(0.7071067811865476));
    CHECK(t.theta == doctest::Approx(1 - std::pow(0.7071067811865476, 1.8)));
    CHECK(t.direction.isApprox(Eigen::Vector3d(-0.25, -0.5, 0)));
    CHECK(t.inside);
    CHECK_FALSE(sphincter_terms(m, {10, 5, 11}, {0, 0, 1}).inside);  // deeper than b
    CHECK(sphincter_profile(1.0) == 0.0);
    CHECK(sphincter_profile(0.0) == 1.0);

    std::vector<Eigen::Vector3d> pts;
    for (int i = -22; i <= 22; ++i)
        for (int j = -12; j <= 12; ++j) pts.push_back({double(i), double(j), 0.0});
    Eigen::MatrixXd V(Eigen::Index(pts.size()), 3);
    for (size_t k = 0; k < pts.size(); ++k) V.row(Eigen::Index(k)) = pts[k].transpose();
    SkinGeometry g;
    g.normals = Eigen::MatrixXd::Zero(V.rows(), 3);
    g.normals.col(2).setOnes();
    g.areas = Eigen::VectorXd::Constant(V.rows(), 1.0);
    const Eigen::MatrixXd f = sphincter_muscle_force(m, V, g, {});
    // The closing force a sensor between the halves measures: 2 T on each half.
    double upper = 0, lower = 0;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        if (V(i, 1) > 0) upper -= f(i, 1);
        if (V(i, 1) < 0) lower += f(i, 1);
    }
    CHECK(upper == doctest::Approx(2 * 2.0).epsilon(1e-12));
    CHECK(lower == doctest::Approx(2 * 2.0).epsilon(1e-12));
    CHECK(f.colwise().sum().norm() < 1e-12);  // a closed ring pulls in balance
    // A circular ring pulling toward its centre: the pulls' magnitudes add up to
    // 2 pi T (T / R per unit length of a closed ring), to the grid's resolution.
    PlacedMuscle c = m;
    c.semi_axes_mm = {10, 10};
    c.centre_pull = 1;
    std::vector<Eigen::Vector3d> fine;
    for (int i = -110; i <= 110; ++i)
        for (int j = -110; j <= 110; ++j) fine.push_back({0.1 * i, 0.1 * j, 0.0});
    Eigen::MatrixXd W(Eigen::Index(fine.size()), 3);
    for (size_t k = 0; k < fine.size(); ++k) W.row(Eigen::Index(k)) = fine[k].transpose();
    SkinGeometry gw;
    gw.normals = Eigen::MatrixXd::Zero(W.rows(), 3);
    gw.normals.col(2).setOnes();
    gw.areas = Eigen::VectorXd::Constant(W.rows(), 0.01);
    const Eigen::MatrixXd fc = sphincter_muscle_force(c, W, gw, {});
    CHECK(fc.rowwise().norm().sum() == doctest::Approx(2 * M_PI * 2.0).epsilon(0.01));
    // The node at (10, 5): along its direction, in proportion to theta.
    const Eigen::Index k = Eigen::Index((10 + 22) * 25 + (5 + 12));
    CHECK(f.row(k).normalized().isApprox(Eigen::RowVector3d(-0.25, -0.5, 0).normalized()));
}

TEST_CASE("the shipped template, FACS table and emotions load and agree") {
    const MuscleTemplate t = default_muscle_template();
    CHECK(t.muscles.size() >= 30);
    int left = 0, right = 0, sphincters = 0;
    for (const MuscleSpec& m : t.muscles) {
        left += m.side == 'l';
        right += m.side == 'r';
        sphincters += m.type == MuscleType::Sphincter;
        CHECK_MESSAGE(!m.source.empty(), m.name);
    }
    CHECK(left == right);
    CHECK(sphincters == 6);  // orbital and palpebral on each side, the mouth's marginal and peripheral parts
    CHECK(t.force_per_width_default > 0);
    CHECK(t.force_per_width_groups.count("maximal smile") == 1);
    CHECK(t.muscles[size_t(t.find("zygomaticus_major_l"))].force_group == "maximal smile");
    for (const MuscleSpec& m : t.muscles) CHECK_MESSAGE(m.width > 0, m.name);
    for (const char* name : {"frontalis_medial_l", "frontalis_lateral_r", "corrugator_supercilii_l",
                             "depressor_supercilii_l", "depressor_glabellae_r", "orbicularis_oculi_orbital_l",
                             "orbicularis_oculi_palpebral_r", "levator_labii_superioris_alaeque_nasi_l",
                             "zygomaticus_minor_l", "zygomaticus_major_r", "levator_anguli_oris_l", "buccinator_l",
                             "risorius_r", "depressor_anguli_oris_l", "depressor_labii_inferioris_r", "mentalis_l",
                             "incisivus_superior_l", "incisivus_inferior_r", "orbicularis_oris", "orbicularis_oris_peripheral",
                             "nasalis_l"})
        CHECK_MESSAGE(t.find(name) >= 0, name);
    const MuscleSpec& zl = t.muscles[size_t(t.find("zygomaticus_major_l"))];
    const MuscleSpec& zr = t.muscles[size_t(t.find("zygomaticus_major_r"))];
    CHECK(zr.insertion.landmark == "mouth_corner_r");
    CHECK(zr.origin.offset.x() == -zl.origin.offset.x());
    CHECK(zr.origin.offset.y() == zl.origin.offset.y());

    const FacsTable facs = default_facs(t);
    CHECK(facs.intensity('B', "") == doctest::Approx(0.4));
    const ActionUnit* au12 = facs.find(12);
    REQUIRE(au12);
    REQUIRE(au12->muscles.size() == 2);
    CHECK(au12->muscles[0].first == "zygomaticus_major_l");
    CHECK(facs.find(26)->jaw_deg > 0);
    CHECK(facs.find(27)->jaw_deg == doctest::Approx(33.0));  // Ferrario et al. 2005: 34 / 32 degrees
    CHECK(facs.find(45)->lids == 1.0);                        // the blink closes the lids
    CHECK(facs.find(43)->lids == 1.0);
    // The jaw's thrust and sideways excursion (Woelfel et al. 2014, 316 young
    // adults: protrusion 8.0 mm, lateral excursions 9.2 / 9.4 mm), and AU 8
    // closing the lips against AU 26's opening.
    CHECK(facs.find(29)->jaw_forward_mm == 8.0);
    CHECK(facs.find(30)->jaw_lateral_mm == doctest::Approx((9.2 + 9.4) / 2));
    CHECK(facs.find(30)->sideways());
    CHECK(facs.find(8)->lips_closed_jaw_deg == facs.find(26)->jaw_deg);

    const EmotionSet e = default_emotions(facs);
    for (const char* name : {"surprise", "fear", "disgust", "anger", "happiness", "sadness"})
        CHECK_MESSAGE(e.find(name), name);
    std::vector<std::string> names;
    for (const MuscleSpec& m : t.muscles) names.push_back(m.name);
    const Emotion* surprise = e.find("surprise");
    const Activation a = emotion_activation(*surprise, facs, names);
    const auto idx = [&](const std::string& n) { return Eigen::Index(t.find(n)); };
    CHECK(a.muscles(idx("frontalis_medial_l")) == doctest::Approx(1.0));
    CHECK(a.muscles(idx("levator_palpebrae_superioris_r")) == doctest::Approx(0.4));  // 5B
    // Surprise opens the mouth: AU 26 at E, the relaxed jaw drop of one finger between
    // the teeth (formats/facial_motion.json jaw.au26_deg).
    // 15.8 mm at the lower incisal point, 88 mm from the condylar axis (Bonwill).
    CHECK(a.jaw_deg == doctest::Approx(2 * std::asin(15.8 / (2 * 88.0)) * 180 / M_PI).epsilon(0.005));
    Emotion without_jaw = *surprise;
    without_jaw.jaw = false;
    CHECK(emotion_activation(without_jaw, facs, names).jaw_deg == 0.0);
}

TEST_CASE("recipes: parsing and errors") {
    const MuscleTemplate t = default_muscle_template();
    const FacsTable facs = default_facs(t);
    const auto terms = parse_facs_recipe("1 + 2+5B+26", facs, "f.json", "x");
    REQUIRE(terms.size() == 4);
    CHECK(terms[2].au == 5);
    CHECK(terms[2].letter == 'B');
    CHECK(terms[2].intensity == doctest::Approx(0.4));
    CHECK(error_of([&] { parse_facs_recipe("1+3", facs, "f.json", "emotions[0].recipe"); })
              .find("f.json: emotions[0].recipe") != std::string::npos);
    CHECK(error_of([&] { parse_facs_recipe("1+12Q", facs, "f.json", "r"); }).find("12Q") != std::string::npos);
    CHECK(error_of([&] { parse_facs_recipe("1++2", facs, "f.json", "r"); }).find("malformed") != std::string::npos);
    CHECK(error_of([&] { parse_facs_recipe("12+12", facs, "f.json", "r"); }).find("twice") != std::string::npos);
    // A sideways jaw unit needs a side, which a recipe of both sides has not.
    const std::string sideways = error_of([&] { parse_facs_recipe("26+30", facs, "f.json", "emotions[2].recipe"); });
    CHECK(sideways.find("emotions[2].recipe") != std::string::npos);
    CHECK(sideways.find("needs a side") != std::string::npos);
    // A sideways unit moves the jaw only.
    const std::string bad = temp_file("sideways.json", R"({"format": "mimik-facs", "version": 1,
        "intensities": {"A": 0.1, "B": 0.3, "C": 0.5, "D": 0.8, "E": 1},
        "action_units": [{"au": 30, "name": "jaw sideways", "muscles": {"risorius": 1}, "jaw_lateral_mm": 9}]})");
    const std::string msg = error_of([&] { load_facs(bad, t); });
    CHECK(msg.find("action_units[0].jaw_lateral_mm") != std::string::npos);
    CHECK(msg.find("jaw only") != std::string::npos);
    std::remove(bad.c_str());
    // The gaze's lid motion: [x, y] per margin, within 15 mm; the shipped units.
    for (const auto& [gaze, field] : {std::pair<const char*, const char*>{R"({"upper_mm": [1], "lower_mm": [0, 1]})", "gaze.upper_mm"},
                                      {R"({"upper_mm": [0, 1]})", "gaze.lower_mm"},
                                      {R"({"upper_mm": [0, 40], "lower_mm": [0, 1]})", "gaze.upper_mm[1]"},
                                      {R"([0, 1])", "gaze"}}) {
        const std::string f = temp_file("gaze.json", std::string(R"({"format": "mimik-facs", "version": 1,
        "intensities": {"A": 0.1, "B": 0.3, "C": 0.5, "D": 0.8, "E": 1},
        "action_units": [{"au": 64, "name": "eyes down", "muscles": {}, "gaze": )") + gaze + "}]}");
        const std::string e = error_of([&] { load_facs(f, t); });
        CHECK_MESSAGE(e.find(std::string("action_units[0].") + field) != std::string::npos, e);
        std::remove(f.c_str());
    }
    const FacsTable shipped = default_facs(t);
    REQUIRE(shipped.find(64) != nullptr);
    CHECK(shipped.find(64)->gazes());
    CHECK(shipped.find(64)->gaze_mm[1] < 0);  // the upper lid goes down
    CHECK(shipped.find(63)->gaze_mm[1] > 0);
    CHECK(shipped.find(61)->gaze_mm[0] == -shipped.find(62)->gaze_mm[0]);
    CHECK(gaze_field_name('r', 3) == "gaze_r_lower_y");
    // The lips' roll: [y, z] per lip, within 20 mm; the shipped unit rolls both lips in (back).
    for (const auto& [roll, field] : {std::pair<const char*, const char*>{R"({"upper_mm": [1, 2, 3], "lower_mm": [0, 1]})", "lip_roll.upper_mm"},
                                      {R"({"upper_mm": [0, 1]})", "lip_roll.lower_mm"},
                                      {R"({"upper_mm": [0, 1], "lower_mm": [0, -25]})", "lip_roll.lower_mm[1]"},
                                      {R"("in")", "lip_roll"}}) {
        const std::string f = temp_file("roll.json", std::string(R"({"format": "mimik-facs", "version": 1,
        "intensities": {"A": 0.1, "B": 0.3, "C": 0.5, "D": 0.8, "E": 1},
        "action_units": [{"au": 28, "name": "lip suck", "muscles": {}, "lip_roll": )") + roll + "}]}");
        const std::string e = error_of([&] { load_facs(f, t); });
        CHECK_MESSAGE(e.find(std::string("action_units[0].") + field) != std::string::npos, e);
        std::remove(f.c_str());
    }
    REQUIRE(shipped.find(28) != nullptr);
    CHECK(shipped.find(28)->rolls_lips());
    CHECK(shipped.find(28)->lip_roll_mm[1] < 0);  // the upper lip's margin goes back
    CHECK(shipped.find(28)->lip_roll_mm[3] < 0);
    CHECK(lip_roll_field_name(2) == "lip_roll_lower_y");
}

TEST_CASE("emotions with explicit muscle activations (as mimik-editor saves them)") {
    const MuscleTemplate t = default_muscle_template();
    const FacsTable facs = default_facs(t);
    std::vector<std::string> names;
    for (const MuscleSpec& m : t.muscles) names.push_back(m.name);
    const std::string p = temp_file("edited.json",
        R"({"format": "mimik-emotions", "version": 1, "emotions": [
             {"name": "smirk", "muscles": {"zygomaticus_major_l": 0.8, "buccinator_l": 0.25}, "jaw": true, "jaw_deg": 3},
             {"name": "typo", "recipe": "12", "muscles": {"zygomaticus_mayor_l": 1}},
             {"name": "wry", "muscles": {"lid_l": 0.5, "jaw_left": 0.5, "jaw_forward": 1, "lips_closed": 0.25}}]})");
    const EmotionSet e = load_emotions(p, facs);
    const Activation a = emotion_activation(e.emotions[0], facs, names);
    CHECK(a.muscles(t.find("zygomaticus_major_l")) == 0.8);
    CHECK(a.muscles(t.find("buccinator_l")) == 0.25);
    CHECK(a.muscles(t.find("zygomaticus_major_r")) == 0.0);
    CHECK(a.jaw_deg == 3.0);
    const std::string msg = error_of([&] { emotion_activation(e.emotions[1], facs, names); });
    CHECK(msg.find(p) != std::string::npos);
    CHECK(msg.find("emotions[1]") != std::string::npos);
    CHECK(msg.find("zygomaticus_mayor_l") != std::string::npos);
    // The editor's other stored fields: the lid closing and the jaw's other
    // movements, as fractions of the fields as baked (their references).
    const Activation w = emotion_activation(e.emotions[2], facs, names);
    CHECK(w.lid_l == 0.5);
    CHECK(w.lid_r == 0.0);
    CHECK(w.jaw_lateral_mm == doctest::Approx(0.5 * facs.find(30)->jaw_lateral_mm));
    CHECK(w.jaw_forward_mm == doctest::Approx(facs.find(29)->jaw_forward_mm));
    CHECK(w.lips_closed_jaw_deg == doctest::Approx(0.25 * facs.find(8)->lips_closed_jaw_deg));
    CHECK(w.muscles.cwiseAbs().maxCoeff() == 0.0);
    std::remove(p.c_str());
}

TEST_CASE("template validation names the file, the field and the value") {
    const std::string good = std::string(
        R"({"format": "mimik-muscles", "version": 2, "force_per_width_n_per_mm": {"default": 0.5},
           "muscles": [{"name": "m", "type": "linear", "sides": "both", "width": WIDTH,
                        "origin": {"landmark": "nasion", "offset": [0, 1, 0]},
                        "insertion": {"landmark": "nasion", "offset": [0, 0, 0]}}],
           "jaw": {"condyle": {"landmark": "tragus_l"}, "reference_deg": 10, "max_deg": 30}})");
    auto with = [&](const std::string& w) {
        std::string s = good;
        s.replace(s.find("WIDTH"), 5, w);
        return s;
    };
    const MuscleTemplate ok = load_muscle_template(temp_file("ok.json", with("0.2")));
    CHECK(ok.muscles.size() == 2);
    const std::string p = temp_file("bad.json", with("-2"));
    const std::string msg = error_of([&] { load_muscle_template(p); });
    CHECK(msg.find(p) != std::string::npos);
    CHECK(msg.find("muscles[0].width") != std::string::npos);
    CHECK(msg.find("-2") != std::string::npos);
    const std::string p2 = temp_file("bad2.json", with("\"wide\""));
    CHECK(error_of([&] { load_muscle_template(p2); }).find("must be a number") != std::string::npos);
    const std::string p3 = temp_file("bad3.json", "{\"format\": \"mimik-muscles\", \"version\": 3}");
    CHECK(error_of([&] { load_muscle_template(p3); }).find("version") != std::string::npos);
    std::remove(p.c_str());
    std::remove(p2.c_str());
    std::remove(p3.c_str());
    // The force-length relation: absent, the full force at every length; its
    // corners in order, each error naming its field and value.
    CHECK_FALSE(ok.force_length.enabled);
    auto with_curve = [&](const std::string& curve) {
        std::string s = with("0.2");
        s.insert(s.rfind('}'), ", \"force_length\": " + curve);
        return s;
    };
    const MuscleTemplate fl = load_muscle_template(temp_file(
        "fl.json", with_curve(R"({"min_length": 0.5, "transition_length": 0.7, "shallow_ascending_slope": 0.9, "max_length": 1.7})")));
    CHECK(fl.force_length.enabled);
    CHECK(fl.force_length(0.7) == doctest::Approx(1 - 0.9 * 0.3));
    const std::string p4 = temp_file(
        "bad4.json", with_curve(R"({"min_length": 0.5, "transition_length": 0.4, "shallow_ascending_slope": 0.9, "max_length": 1.7})"));
    const std::string m4 = error_of([&] { load_muscle_template(p4); });
    CHECK(m4.find("force_length.transition_length") != std::string::npos);
    CHECK(m4.find("0.4") != std::string::npos);
    const std::string p5 = temp_file(
        "bad5.json", with_curve(R"({"min_length": 0.5, "transition_length": 0.7, "shallow_ascending_slope": 4, "max_length": 1.7})"));
    CHECK(error_of([&] { load_muscle_template(p5); }).find("force_length.shallow_ascending_slope") != std::string::npos);
    const std::string p6 = temp_file("bad6.json", with_curve(R"({"min_length": 0.5, "transition_length": 0.7})"));
    CHECK(error_of([&] { load_muscle_template(p6); }).find("shallow_ascending_slope") != std::string::npos);
    for (const std::string& q : {p4, p5, p6}) std::remove(q.c_str());

    const MuscleTemplate t = default_muscle_template();
    const std::string f = temp_file("facs.json",
        R"({"format": "mimik-facs", "version": 1, "intensities": {"A": 0.2, "B": 0.4, "C": 0.6, "D": 0.8, "E": 1},
           "action_units": [{"au": 12, "name": "x", "muscles": {"zygomaticus_mayor": 1}}]})");
    const std::string fm = error_of([&] { load_facs(f, t); });
    CHECK(fm.find("action_units[0].muscles.zygomaticus_mayor") != std::string::npos);
    std::remove(f.c_str());
}
