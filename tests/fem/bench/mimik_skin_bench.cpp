// The linear and the nonlinear skin on the phantom (the 8 000-node demo face)
// and, when the shared data is present, on james, in the same run:
//   mimik-skin-bench [--heads phantom,james] [--jaw-deg 25] [--previews DIR] [--threads 2]
//                    [--single FIELD]
// Prints, per head and skin: the bake time (expression bake and the demo's
// whole pipeline: head model + bake) and their ratio; for the jaw at --jaw-deg
// and each emotion at full intensity the measures of issue 12: the share of
// the rigid mandible's motion that the chin skin follows, triangle flips, the
// largest stretch (or compression, as 1 / stretch) of triangles next to rigid
// nodes; with --previews the emotion preview PNGs of both skins.
// --single FIELD solves one field of the nonlinear bake alone (a muscle by its
// name at activation 1, or "jaw" at --jaw-deg) beside the whole linear bake:
// its Newton history and time, its largest displacement against the linear
// field's, and for the jaw the measures above.
#include "bake/bake_expressions.hpp"
#include "bake/nonlinear_fields.hpp"
#include "fem/skin_model_from_head.hpp"
#include "core/error.hpp"
#include "muscles/attached_muscle_force.hpp"
#include "preview/expression_previews.hpp"
#include "tissue/build_head_model.hpp"

#include "acquire/scan/scan.hpp"
#include "acquire/volume/head_phantom.hpp"
#include "acquire/volume/read_volume_head.hpp"
#include "acquire/volume/scan_volume.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace mimik;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Measures {
    double chin_follow = 0;   // sum d.m / sum m.m over chin skin nodes (jaw only)
    int flips = 0;            // triangles with a free node whose normal turned by more than 90 degrees
    double border_stretch = 1;  // max over triangles touching a rigid node of max(l_max, 1 / l_min)
    double max_stretch = 1;     // the same over all triangles with a free node
};

// principal stretches of triangle f under displacement U
Eigen::Vector2d stretches(const Eigen::MatrixXd& V, const Eigen::MatrixXd& U, const Eigen::Vector3i& f) {
    Eigen::Matrix<double, 3, 2> D, d;
    for (int k = 0; k < 2; ++k) {
        D.col(k) = (V.row(f[k + 1]) - V.row(f[0])).transpose();
        d.col(k) = (V.row(f[k + 1]) + U.row(f[k + 1]) - V.row(f[0]) - U.row(f[0])).transpose();
    }
    const Eigen::Matrix2d G = D.transpose() * D, g = d.transpose() * d;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(g, G);
    return eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

Measures measure(const HeadModel& head, const Eigen::MatrixXd& U, const Eigen::MatrixXd* rigid_motion) {
    Measures m;
    const Eigen::MatrixXd& V = head.V;
    for (int i = 0; i < head.F.rows(); ++i) {
        const Eigen::Vector3i f = head.F.row(i).transpose();
        int held = 0;
        for (int k = 0; k < 3; ++k) held += head.rigid[size_t(f[k])] ? 1 : 0;
        if (held == 3) continue;  // prescribed (a triangle between skull and mandible may tear): not the skin's doing
        const Eigen::Vector3d p0 = V.row(f[0]).transpose(), p1 = V.row(f[1]).transpose(), p2 = V.row(f[2]).transpose();
        const Eigen::Vector3d q0 = p0 + U.row(f[0]).transpose(), q1 = p1 + U.row(f[1]).transpose(),
                              q2 = p2 + U.row(f[2]).transpose();
        const Eigen::Vector3d n0 = (p1 - p0).cross(p2 - p0), n1 = (q1 - q0).cross(q2 - q0);
        if (n0.dot(n1) <= 0) ++m.flips;
        const Eigen::Vector2d l = stretches(V, U, f);
        const double s = std::max(l.maxCoeff(), 1.0 / std::max(l.minCoeff(), 1e-12));
        m.max_stretch = std::max(m.max_stretch, s);
        if (held > 0) m.border_stretch = std::max(m.border_stretch, s);
    }
    if (rigid_motion && head.landmarks.count("chin")) {
        const Eigen::Vector3d chin = head.landmarks.at("chin");
        double dm = 0, mm = 0;
        for (int v = 0; v < V.rows(); ++v) {
            if (head.rigid[size_t(v)] || (V.row(v).transpose() - chin).norm() > 12.0) continue;
            dm += U.row(v).dot(rigid_motion->row(v));
            mm += rigid_motion->row(v).squaredNorm();
        }
        m.chin_follow = mm > 0 ? dm / mm : 0;
    }
    return m;
}

HeadModel make_head(const std::string& which) {
    if (which == "phantom") {
        const VolumeHead vh = volume_head_from_phantom(make_phantom(PhantomOptions{}));
        HeadModel h = build_head_model(scan_volume(vh, VolumeScanOptions{}, silent_progress()), HeadModelOptions{},
                                       silent_progress());
        if (h.source.empty()) h.source = "phantom";
        return h;
    }
    const std::string dir = std::string(MIMIK_SHARED_DATA_DIR) + "/scans/james";
    ScanImportOptions io;
    io.landmarks = load_landmarks(dir + "/james.ljson");
    ScanImportReport rep;
    const ScanMesh mesh = import_scan(dir + "/james.obj", io, &rep, silent_progress());
    HeadModel h = build_head_model(scan_mesh(mesh, rep.landmarks, {}, silent_progress()), HeadModelOptions{},
                                   silent_progress());
    if (h.source.empty()) h.source = "james";
    return h;
}

void print_measures(const char* skin, const std::string& what, const Measures& m, bool jaw) {
    std::printf("  %-9s %-10s", skin, what.c_str());
    if (jaw) std::printf(" chin follows %5.1f %%", 100 * m.chin_follow);
    else std::printf("                    ");
    std::printf("  flips %3d  stretch at rigid borders %.2fx  anywhere %.2fx\n", m.flips, m.border_stretch,
                m.max_stretch);
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> heads = {"phantom", "james"};
    double jaw_deg = 25;
    std::string previews;
    int threads = 2;
    std::string single;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--heads") {
            heads.clear();
            std::stringstream s(next());
            for (std::string h; std::getline(s, h, ',');) heads.push_back(h);
        } else if (a == "--jaw-deg") jaw_deg = std::stod(next());
        else if (a == "--previews") previews = next();
        else if (a == "--threads") threads = std::stoi(next());
        else if (a == "--single") single = next();
        else {
            std::fprintf(stderr, "usage: %s [--heads phantom,james] [--jaw-deg 25] [--previews DIR] [--threads 2] [--single FIELD]\n", argv[0]);
            return 2;
        }
    }
    try {
        for (const std::string& which : heads) {
            if (which == "james" && !std::filesystem::exists(std::string(MIMIK_SHARED_DATA_DIR) + "/scans/james/james.obj")) {
                std::printf("james: SKIP (shared data absent)\n");
                continue;
            }
            const auto t0 = Clock::now();
            const HeadModel head = make_head(which);
            const double t_head = since(t0);
            BakeOptions lin;
            lin.solver.threads = threads;
            BakeOptions non = lin;
            non.skin = BakeOptions::Skin::Nonlinear;
            non.threads = threads;
            const auto t1 = Clock::now();
            const ExpressionBake bl = bake_expressions(head, lin);
            const double t_lin = since(t1);
            std::printf("%s: head model %.2f s, linear expression bake %.2f s (nonlinear running)\n", which.c_str(),
                        t_head, t_lin);
            std::fflush(stdout);
            // the jaw at jaw_deg through the blend formula of each bake
            Eigen::MatrixXd rigid = Eigen::MatrixXd::Zero(head.V.rows(), 3);
            for (int v = 0; v < head.V.rows(); ++v) {
                if (head.bone(v) != 2) continue;
                const Eigen::Vector3d x = head.V.row(v).transpose();
                rigid.row(v) = (rotate_about_jaw_axis(bl.jaw_axis, x, jaw_deg) - x).transpose();
            }
            FieldRecipe jaw;
            jaw.jaw_deg = jaw_deg;
            char label[32];
            std::snprintf(label, sizeof label, "jaw %.0f deg", jaw_deg);
            if (!single.empty()) {
                std::vector<MuscleForceAt> forces;
                std::vector<std::string> names;
                std::size_t muscle = 0;
                if (single != "jaw") {
                    while (muscle < bl.muscle_names.size() && bl.muscle_names[muscle] != single) ++muscle;
                    if (muscle == bl.muscle_names.size())
                        throw Error(ErrorKind::Usage, "--single: no muscle or jaw named " + single);
                    auto attached = std::make_shared<const AttachedMuscleForce>(head, bl.muscles[muscle]);
                    forces.push_back([attached](const Eigen::MatrixXd& V) { return (*attached)(V); });
                    names.push_back(single);
                }
                {
                    // what a Newton step is made of, on this head
                    const fem::NonlinearSkinSolver probe(fem::skin_model(head));
                    const fem::NonlinearLoad none;
                    auto t = Clock::now();
                    (void)probe.gradient(probe.rest_coefficients(), none);
                    const double t_grad = since(t);
                    t = Clock::now();
                    (void)probe.tangent(probe.rest_coefficients(), none);
                    std::printf("%s: one gradient %.2f s, one tangent assembly %.2f s\n", which.c_str(), t_grad,
                                since(t));
                }
                const auto t2 = Clock::now();
                const NonlinearFields f = solve_nonlinear_fields(head, names, forces,
                                                                 single == "jaw" ? &bl.jaw_axis : nullptr, jaw_deg,
                                                                 threads, silent_progress());
                const double t_non = since(t2);
                const fem::NonlinearSolution& s = single == "jaw" ? f.jaw : f.muscles.front();
                const Eigen::MatrixXd linear = single == "jaw" ? bl.field(jaw) : bl.muscle_fields[muscle];
                std::printf("%s: %ld nodes, %ld free unknowns; the nonlinear field of %s alone: %.1f s (%.1fx the "
                            "whole linear expression bake), %s\n",
                            which.c_str(), long(head.V.rows()), f.unknowns, single.c_str(), t_non, t_non / t_lin,
                            residual_history_text(s).c_str());
                std::printf("  largest displacement: nonlinear %.2f mm, linear %.2f mm\n",
                            s.displacement.rowwise().norm().maxCoeff(), linear.rowwise().norm().maxCoeff());
                if (single == "jaw") {
                    print_measures("linear", label, measure(head, linear, &rigid), true);
                    print_measures("nonlinear", label, measure(head, s.displacement, &rigid), true);
                }
                continue;
            }
            const auto t2 = Clock::now();
            const ExpressionBake bn = bake_expressions(head, non);
            const double t_non = since(t2);
            std::printf("%s: %ld nodes, %zu fields; head model %.2f s\n", which.c_str(), long(head.V.rows()),
                        bl.residuals.size(), t_head);
            std::printf("  expression bake: linear %.2f s, nonlinear %.2f s: %.2fx\n", t_lin, t_non, t_non / t_lin);
            std::printf("  head model + bake: linear %.2f s, nonlinear %.2f s: %.2fx\n", t_head + t_lin,
                        t_head + t_non, (t_head + t_non) / (t_head + t_lin));
            int factorisations = 0;
            for (std::size_t k = 0; k < bn.residual_histories.size(); ++k)
                factorisations += int(bn.residual_histories[k].size()) - 1;
            std::printf("  nonlinear: %d Newton iterations over %zu fields, worst final residual %.1e\n",
                        factorisations, bn.residual_histories.size(),
                        *std::max_element(bn.residuals.begin(), bn.residuals.end()));
            print_measures("linear", label, measure(head, bl.field(jaw), &rigid), true);
            print_measures("nonlinear", label, measure(head, bn.field(jaw), &rigid), true);
            for (std::size_t e = 0; e < bl.emotion_names.size(); ++e) {
                print_measures("linear", bl.emotion_names[e], measure(head, bl.emotion_fields[e], nullptr), false);
                print_measures("nonlinear", bn.emotion_names[e], measure(head, bn.emotion_fields[e], nullptr), false);
            }
            if (!previews.empty()) {
                for (const auto& [skin, b] : {std::pair<const char*, const ExpressionBake*>{"linear", &bl},
                                              {"nonlinear", &bn}}) {
                    const std::string dir = previews + "/" + which + "_" + skin;
                    std::filesystem::create_directories(dir);
                    for (const std::string& p : write_emotion_previews(head, *b, dir, PreviewOptions{}))
                        std::printf("  wrote %s\n", p.c_str());
                }
            }
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return e.exit_code();
    }
    return 0;
}
