#include "bake/nonlinear_fields.hpp"

#include "core/error.hpp"
#include "fem/skin_model_from_head.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

namespace mimik {

std::string residual_history_text(const fem::NonlinearSolution& s) {
    std::string t = std::to_string(s.iterations) + " factorisations + " + std::to_string(s.chord_steps) +
                    " chord steps, " + std::to_string(s.step_lambda.size()) +
                    " load step" + (s.step_lambda.size() == 1 ? "" : "s") + ", residuals";
    char buf[32];
    for (double r : s.residual_history) {
        std::snprintf(buf, sizeof buf, " %.1e", r);
        t += buf;
    }
    return t;
}

NonlinearFields solve_nonlinear_fields(const HeadModel& head, const std::vector<std::string>& names,
                                       const std::vector<MuscleForceAt>& muscles, const JawAxis* jaw,
                                       double jaw_deg, int threads, Progress& progress,
                                       const std::vector<std::pair<std::string, MandibleMove>>& moves) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool labelled = head.bone.size() == head.V.rows();
    fem::RigidBodies bodies;
    bodies.node_body.assign(static_cast<std::size_t>(head.V.rows()), 0);
    bodies.spring_body.assign(head.springs.size(), 0);
    for (Eigen::Index v = 0; labelled && v < head.V.rows(); ++v)
        if (head.bone(v) == 2) bodies.node_body[static_cast<std::size_t>(v)] = 1;
    for (std::size_t j = 0; labelled && j < head.springs.size(); ++j) {
        const int node = head.springs[j].node;
        if (node >= 0 && node < head.V.rows() && head.bone(node) == 2) bodies.spring_body[j] = 1;
    }
    fem::NonlinearOptions options;
    options.threads = std::max(1, threads);
    // CHOLMOD's BLAS on one thread, whatever OPENBLAS_NUM_THREADS says:
    // OpenBLAS's threaded factorisation rounds differently with one and two
    // threads, and a bake must write the same bytes (docs/batch.md). The
    // fields solved side by side use the cores instead.
    options.linear.threads = 1;
    // The fields are stored quantised to 0.01 mm on displacements of up to
    // ~20 mm: a relative residual of 1e-8 is far below what the file keeps.
    options.tolerance = 1e-8;
    options.chord_steps = true;
    options.max_iterations = 60;
    const fem::NonlinearSkinSolver solver(fem::skin_model(head), bodies, options);

    std::vector<fem::NonlinearLoad> loads;
    for (const MuscleForceAt& f : muscles) {
        fem::NonlinearLoad l;
        l.follower = f;
        loads.push_back(std::move(l));
    }
    if (jaw) {
        fem::NonlinearLoad l;
        l.bodies.resize(2);
        l.bodies[1].pivot = jaw->centre();
        l.bodies[1].axis = jaw->direction();
        l.bodies[1].angle_rad = jaw_deg * M_PI / 180.0;
        loads.push_back(std::move(l));
    }
    for (const auto& [name, move] : moves) {
        fem::NonlinearLoad l;
        l.bodies.resize(2);
        l.bodies[1].pivot = move.pivot;
        l.bodies[1].axis = move.axis;
        l.bodies[1].angle_rad = move.angle_deg * M_PI / 180.0;
        l.bodies[1].translation = move.translation;
        loads.push_back(std::move(l));
    }
    // the name of load j in messages
    const std::size_t first_move = muscles.size() + (jaw ? 1 : 0);
    auto field_name = [&](std::size_t j) {
        return j < muscles.size() ? (j < names.size() ? names[j] : "muscle " + std::to_string(j))
               : j < first_move   ? std::string("jaw")
                                  : moves[j - first_move].first;
    };
    std::vector<fem::NonlinearSolution> solutions;
    try {
        solutions = solver.solve(loads);
    } catch (const Error& e) {
        // name the field: the solver names the load by its index
        std::string what = e.what();
        for (std::size_t j = loads.size(); j-- > 0;) {
            const std::string key = "load " + std::to_string(j);
            const std::size_t at = what.find(key);
            if (at != std::string::npos) {
                what.replace(at, key.size(), "the field of " + field_name(j));
                break;
            }
        }
        throw Error(e.kind(), head.source + ": " + what);
    }
    NonlinearFields out;
    out.unknowns = static_cast<long>(solver.unknowns().free_unknowns.size());
    for (std::size_t j = 0; j < solutions.size(); ++j) {
        progress.info(field_name(j) + ": " + residual_history_text(solutions[j]));
        if (j < muscles.size())
            out.muscles.push_back(std::move(solutions[j]));
        else if (j < first_move)
            out.jaw = std::move(solutions[j]);
        else
            out.moves.push_back(std::move(solutions[j]));
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace mimik
