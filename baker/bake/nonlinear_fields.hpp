#pragma once
// The basis fields of the geometrically nonlinear skin (fem/nonlinear_skin_solver.hpp),
// each solved at full intensity: every muscle at activation 1 with its force
// evaluated on the deformed surface (a follower load), and the jaw as the exact
// rotation of the mandible about the condyle axis (its held skin nodes and the
// anchors of the springs of its nodes move with it; the skull stays). The first
// iterate of every field is the linear solution of the same skin (one
// factorisation at rest for all fields); fields are solved two at a time.

#include "core/head_model.hpp"
#include "core/progress.hpp"
#include "fem/nonlinear_skin_solver.hpp"
#include "muscles/jaw_rotation.hpp"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace mimik {

// The force field (#V x 3, N) of one muscle at full activation on the skin at
// positions V (#V x 3, mm).
using MuscleForceAt = std::function<Eigen::MatrixXd(const Eigen::MatrixXd& V)>;

struct NonlinearFields {
    std::vector<fem::NonlinearSolution> muscles;  // per muscle, bake order
    fem::NonlinearSolution jaw;                   // at jaw_deg, if a jaw was given
    std::vector<fem::NonlinearSolution> moves;    // per mandible move, in order
    long unknowns = 0;
    double seconds = 0;
};

// head          the skin, its springs and rigid regions (bone == 2: the mandible)
// names         muscle names for messages and the log
// jaw           the condyle axis, or null for no jaw field
// jaw_deg       the angle of the jaw field (degrees, opening positive)
// moves         further rigid motions of the mandible, each a field of its own
//               (name for messages, motion)
// threads       fields solved at the same time
// Throws Error(Numerical) naming the field if Newton fails.
NonlinearFields solve_nonlinear_fields(const HeadModel& head, const std::vector<std::string>& names,
                                       const std::vector<MuscleForceAt>& muscles, const JawAxis* jaw,
                                       double jaw_deg, int threads, Progress& progress,
                                       const std::vector<std::pair<std::string, MandibleMove>>& moves = {});

// "12 Newton steps, residual 1.0e+00 3.2e-02 ... 4.1e-11" for the log.
std::string residual_history_text(const fem::NonlinearSolution& s);

}  // namespace mimik
