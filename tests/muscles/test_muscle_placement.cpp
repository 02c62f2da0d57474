// Muscle placement, force fields and the jaw on the mirror-symmetric synthetic head.
#include <doctest/doctest.h>

#include "core/error.hpp"
#include "muscles/jaw_rotation.hpp"
#include "muscles/muscle_force.hpp"
#include "muscles/place_muscles.hpp"
#include "muscles/template_frame.hpp"
#include "synthetic_head.hpp"

#include <Eigen/Geometry>

#include <cstdio>
#include <fstream>
#include <unistd.h>

using namespace mimik;

namespace {

const HeadModel& head() {
    static const HeadModel h = test::make_synthetic_head();
    return h;
}

const PlacedMuscle& by_name(const std::vector<PlacedMuscle>& ms, const std::string& n) {
    for (const PlacedMuscle& m : ms)
        if (m.name == n) return m;
    FAIL("no muscle " << n);
    return ms.front();
}

Eigen::Vector3d mirror(Eigen::Vector3d p) {
    p.x() = -p.x();
    return p;
}

}  // namespace

TEST_CASE("placement: template frame of the synthetic head") {
    const TemplateFrame f = make_template_frame(head().landmarks, "synthetic");
    CHECK(f.scale_mm == doctest::Approx(63.0).epsilon(1e-3));
    CHECK(f.axes.col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
    CHECK(f.axes.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
    const Eigen::Vector3d p(3, -7, 12);
    CHECK(f.to_template(f.to_head(p)).isApprox(p, 1e-12));
}

TEST_CASE("placement: a point between two landmarks follows the curve through others where the head has them") {
    Landmarks lm = head().landmarks;
    const TemplateFrame f = make_template_frame(lm, "synthetic");
    TemplatePoint p;
    p.between_a = "a";
    p.between_b = "b";
    p.through = {"m"};
    p.fraction = 0.25;
    lm["a"] = Eigen::Vector3d(0, 0, 0);
    lm["b"] = Eigen::Vector3d(20, 0, 0);
    lm["m"] = Eigen::Vector3d(10, 10, 0);  // an arch: two legs of sqrt(200) mm
    // A quarter of the arch's length is half way up its first leg.
    CHECK(resolve_template_point(p, lm, f, "t", "f").isApprox(Eigen::Vector3d(5, 5, 0), 1e-12));
    p.fraction = 0.75;
    CHECK(resolve_template_point(p, lm, f, "t", "f").isApprox(Eigen::Vector3d(15, 5, 0), 1e-12));
    p.fraction = 1;
    CHECK(resolve_template_point(p, lm, f, "t", "f").isApprox(Eigen::Vector3d(20, 0, 0), 1e-12));
    // Without the curve's point: the chord.
    lm.erase("m");
    p.fraction = 0.25;
    CHECK(resolve_template_point(p, lm, f, "t", "f").isApprox(Eigen::Vector3d(5, 0, 0), 1e-12));
}

TEST_CASE("placement: origins on the skull, insertions in the skin, left mirrors right") {
    const MuscleTemplate t = default_muscle_template();
    const std::vector<PlacedMuscle> ms = place_muscles(head(), t);
    CHECK(ms.size() == t.muscles.size());
    for (const PlacedMuscle& m : ms) {
        if (m.type == MuscleType::Linear) {
            double best = 1e300;
            for (int i = 0; i < head().skull.rows(); ++i)
                best = std::min(best, (head().skull.row(i).transpose() - m.origin).norm());
            CHECK_MESSAGE(best == 0.0, m.name);  // snapped onto a skull point
            CHECK_MESSAGE(closest_surface_point(head().V, head().F, m.insertion).distance_mm < 1e-9, m.name);
            CHECK_MESSAGE((m.insertion - m.origin).norm() > 8.0, m.name);
            CHECK_MESSAGE(m.width_mm > 3.0, m.name);
        } else {
            CHECK_MESSAGE(closest_surface_point(head().V, head().F, m.centre).distance_mm < 1e-9, m.name);
            CHECK(std::abs(m.axis_u.dot(m.normal)) < 1e-12);
            CHECK(std::abs(m.axis_v.dot(m.axis_u)) < 1e-12);
        }
        if (m.side == 'l') {
            const PlacedMuscle& r = by_name(ms, mirror_side_name(m.name));
            if (m.type == MuscleType::Linear) {
                CHECK_MESSAGE((mirror(m.origin) - r.origin).norm() < 1e-9, m.name);
                CHECK_MESSAGE((mirror(m.insertion) - r.insertion).norm() < 1e-9, m.name);
            } else {
                CHECK_MESSAGE((mirror(m.centre) - r.centre).norm() < 1e-9, m.name);
            }
        }
        if (m.side == 'm' && m.type == MuscleType::Sphincter) CHECK(std::abs(m.centre.x()) < 1e-9);
    }
    const PlacedMuscle& z = by_name(ms, "zygomaticus_major_l");
    const Eigen::Vector3d corner = head().landmarks.at("mouth_corner_l");
    CHECK((z.insertion - corner).norm() < 6.0);  // at the modiolus, just lateral of the corner
    CHECK(z.insertion.x() > corner.x());
    CHECK(z.origin.y() > corner.y() + 25);  // on the zygomatic bone, above and lateral
    CHECK(z.origin.x() > corner.x() + 10);
    const PlacedMuscle& d = by_name(ms, "depressor_anguli_oris_l");
    int origin_bone = 0;
    for (int i = 0; i < head().skull.rows(); ++i)
        if ((head().skull.row(i).transpose() - d.origin).norm() == 0) origin_bone = head().bone(i);
    CHECK(origin_bone == 2);  // on the mandible
}

TEST_CASE("placement: user overrides") {
    const MuscleTemplate t = default_muscle_template();
    MuscleOverrides o;
    o["zygomaticus_major_l"].force_n = 2.4;
    o["risorius_r"].disabled = true;
    o["buccinator_l"].insertion = Eigen::Vector3d(30, -60, 50);
    o["buccinator_l"].snap = false;
    const std::vector<PlacedMuscle> ms = place_muscles(head(), t, o);
    CHECK(ms.size() == t.muscles.size() - 1);
    CHECK(by_name(ms, "zygomaticus_major_l").force_n == 2.4);
    CHECK(by_name(ms, "zygomaticus_major_l").overridden);
    CHECK(by_name(ms, "buccinator_l").insertion.isApprox(Eigen::Vector3d(30, -60, 50)));

    MuscleOverrides bad;
    bad["zygomaticus_mayor_l"].force_n = 1;
    CHECK_THROWS_AS(place_muscles(head(), t, bad), Error);

    const std::string path = "/tmp/mimik_overrides_" + std::to_string(getpid()) + ".json";
    std::ofstream(path) << R"({"muscles": {"mentalis_l": {"force_n": 0.5, "width_mm": 7}, "nasalis_r": {"disabled": true}}})";
    const MuscleOverrides loaded = load_muscle_overrides(path);
    CHECK(*loaded.at("mentalis_l").force_n == 0.5);
    CHECK(*loaded.at("mentalis_l").width_mm == 7.0);
    CHECK(loaded.at("nasalis_r").disabled);
    std::ofstream(path) << R"({"muscles": {"mentalis_l": {"strenght": 0.5}}})";
    try {
        load_muscle_overrides(path);
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(std::string(e.what()).find("muscles.mentalis_l.strenght") != std::string::npos);
    }
    std::remove(path.c_str());

    HeadModel no_eyes = head();
    no_eyes.landmarks.erase("eye_center_l");
    no_eyes.landmarks.erase("eye_inner_l");
    try {
        place_muscles(no_eyes, t);
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(std::string(e.what()).find("eye_center_l") != std::string::npos);
    }
}

TEST_CASE("placement: force fields point along the fibres, mirror, and vanish on rigid nodes") {
    const MuscleTemplate t = default_muscle_template();
    const std::vector<PlacedMuscle> ms = place_muscles(head(), t);
    const SkinGeometry g = skin_geometry(head().V, head().F);
    for (const PlacedMuscle& m : ms) {
        const Eigen::MatrixXd f = muscle_force(head(), g, m);
        double total = 0;
        for (int i = 0; i < f.rows(); ++i) {
            if (head().rigid[size_t(i)]) CHECK(f.row(i).norm() == 0.0);
            total += f.row(i).norm();
        }
        CHECK_MESSAGE(total > 1e-3, m.name);  // every muscle reaches some skin (N)
        if (m.side != 'l') continue;
        const PlacedMuscle& r = by_name(ms, mirror_side_name(m.name));
        const Eigen::MatrixXd fr = muscle_force(head(), g, r);
        double worst = 0;
        for (int i = 0; i < f.rows(); ++i) {
            if (f.row(i).norm() == 0) continue;
            const int j = test::mirror_node(head(), i);
            REQUIRE(j >= 0);
            Eigen::Vector3d a = f.row(i).transpose();
            a.x() = -a.x();
            worst = std::max(worst, (a - fr.row(j).transpose()).norm());
        }
        CHECK_MESSAGE(worst < 1e-12, m.name);
    }
    // Zygomaticus major next to the mouth corner (a tenth of the fibre toward its
    // origin: the paper's pull ends at the insertion): up and outward (and into the face).
    const PlacedMuscle& z = by_name(ms, "zygomaticus_major_l");
    const Eigen::MatrixXd fz = muscle_force(head(), g, z);
    const int corner = test::nearest_node(head(), z.insertion + 0.1 * (z.origin - z.insertion));
    CHECK(fz(corner, 0) > 0);
    CHECK(fz(corner, 1) > 0);
    const Eigen::Vector3d dir = (z.origin - z.insertion).normalized();
    CHECK(fz.row(corner).normalized().dot(dir.transpose()) == doctest::Approx(1.0));
    // Frontalis pulls the brow up, corrugator toward the mid-line.
    const PlacedMuscle& fm = by_name(ms, "frontalis_medial_l");
    const Eigen::MatrixXd ff = muscle_force(head(), g, fm);
    CHECK(ff(test::nearest_node(head(), fm.insertion), 1) > 0);
    const PlacedMuscle& c = by_name(ms, "corrugator_supercilii_l");
    CHECK(muscle_force(head(), g, c)(test::nearest_node(head(), c.insertion), 0) < 0);
    // The mouth ring's outer part (pars peripheralis) pulls the corners toward the
    // centre; its marginal part (pars marginalis, held at the modioli) presses
    // the lips to the mid-line and leaves the corners' width alone.
    const PlacedMuscle& periph = by_name(ms, "orbicularis_oris_peripheral");
    const PlacedMuscle& oris = by_name(ms, "orbicularis_oris");
    const Eigen::MatrixXd fp = muscle_force(head(), g, periph), fo = muscle_force(head(), g, oris);
    const int lc = test::nearest_node(head(), oris.centre + 0.5 * oris.semi_axes_mm.x() * oris.axis_u);
    const int up = test::nearest_node(head(), oris.centre + 0.5 * oris.semi_axes_mm.y() * oris.axis_v);
    CHECK(fp(lc, 0) < 0);
    CHECK(fp(up, 1) < 0);
    CHECK(std::abs(fp(up, 0)) < 1e-12);
    CHECK(fo(up, 1) < 0);
    // (what is left along x is the tangent projection of a vertical pull: 0.9 %)
    CHECK(std::abs(fo(lc, 0)) < 0.02 * std::abs(fp(lc, 0)));
}

TEST_CASE("placement: the jaw rotates the mandible's tissue columns about the condyle axis") {
    const MuscleTemplate t = default_muscle_template();
    const JawAxis axis = place_jaw(head(), t);
    CHECK(axis.direction().isApprox(Eigen::Vector3d::UnitX(), 1e-9));
    CHECK(axis.condyle_l.x() == doctest::Approx(-axis.condyle_r.x()));
    const JawMotion m = jaw_motion(head(), axis, 10.0);
    CHECK(!m.mandible_nodes.empty());
    const Eigen::AngleAxisd r(10.0 * M_PI / 180.0, axis.direction());
    int moved = 0;
    for (size_t s = 0; s < head().springs.size(); ++s) {
        const Spring& sp = head().springs[s];
        const Eigen::Vector3d d = m.anchor_displacement.row(Eigen::Index(s)).transpose();
        if (head().bone(sp.node) == 2) {
            // The column turns with the bone: its spring pulls the node toward where the
            // rotation takes the node.
            const Eigen::Vector3d x = head().V.row(sp.node).transpose();
            const Eigen::Vector3d expect = axis.centre() + r * (x - axis.centre()) - x;
            CHECK((d - expect).norm() < 1e-12);
            // A rotation keeps the distance to the axis.
            const Eigen::Vector3d rel = x - axis.centre(), rel2 = rel + d;
            const Eigen::Vector3d ax = axis.direction();
            CHECK((rel - rel.dot(ax) * ax).norm() == doctest::Approx((rel2 - rel2.dot(ax) * ax).norm()));
            ++moved;
        } else {
            CHECK(d.norm() == 0.0);
        }
    }
    CHECK(moved > 100);
    // Opening moves the chin down and back.
    const int chin = test::nearest_node(head(), head().landmarks.at("pogonion"));
    CHECK(m.node_displacement(chin, 1) < -5);
    CHECK(m.node_displacement(chin, 2) < 0);
    const int brow = test::nearest_node(head(), head().landmarks.at("brow_inner_l"));
    CHECK(m.node_displacement.row(brow).norm() == 0.0);
}

TEST_CASE("placement: the jaw's thrust and sideways moves are rigid motions of the mandible") {
    const MuscleTemplate t = default_muscle_template();
    JawAxis axis = place_jaw(head(), t);
    // Protrusion: every mandible node and column carried forward by the same mm.
    // (the synthetic head faces +z with its condyles level: forward is +z)
    CHECK(axis.forward().isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
    const JawMotion thrust = jaw_motion(head(), jaw_protrusion(axis, 8.0));
    for (int v : thrust.mandible_nodes) CHECK((thrust.node_displacement.row(v) - Eigen::RowVector3d(0, 0, 8)).norm() < 1e-12);
    // Laterotrusion toward the subject's left turns about the vertical through the
    // left (working) condyle: that condyle stays, the incisal point moves 9 mm
    // toward +x (its sideways motion is the angle times its distance in front of
    // the condyle), distances between mandible points are kept.
    axis.incisal_point = lower_incisal_point(head(), axis, 88.0);
    REQUIRE(axis.incisal_point.allFinite());
    const Eigen::Vector3d mouth = 0.5 * (head().landmarks.at("lip_upper") + head().landmarks.at("lip_lower"));
    const Eigen::Vector3d d = axis.direction();
    auto off_axis = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d r = p - axis.centre();
        return Eigen::Vector3d(r - r.dot(d) * d);
    };
    CHECK(off_axis(axis.incisal_point).norm() == doctest::Approx(88.0));
    CHECK(off_axis(axis.incisal_point).normalized().dot(off_axis(mouth).normalized()) == doctest::Approx(1.0));
    for (const double mm : {9.0, -9.0}) {
        const MandibleMove left = jaw_laterotrusion(axis, mm);
        const Eigen::Vector3d working = mm > 0 ? axis.condyle_l : axis.condyle_r;
        CHECK((left.apply(working) - working).norm() < 1e-12);
        const Eigen::Vector3d i = axis.incisal_point, moved = left.apply(i);
        CHECK((moved - i).dot(axis.direction()) == doctest::Approx(mm).epsilon(1e-12));
        CHECK((moved - working).norm() == doctest::Approx((i - working).norm()).epsilon(1e-12));
        CHECK((moved - i).x() * mm > 0);
        CHECK((moved - i).y() == doctest::Approx(0.0));
        const Eigen::Vector3d a = head().landmarks.at("pogonion"), b = axis.condyle_r;
        CHECK((left.apply(a) - left.apply(b)).norm() == doctest::Approx((a - b).norm()));
    }
    // The opening as a move is the rotation it always was, bit for bit.
    const JawMotion open = jaw_motion(head(), axis, 10.0), as_move = jaw_motion(head(), jaw_opening(axis, 10.0));
    CHECK(open.node_displacement == as_move.node_displacement);
    CHECK(open.anchor_displacement == as_move.anchor_displacement);
}
