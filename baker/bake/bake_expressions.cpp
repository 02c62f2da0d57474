#include "bake/bake_expressions.hpp"

#include "core/error.hpp"
#include "bake/cheek_puff.hpp"
#include "bake/eyelid_fields.hpp"
#include "bake/lip_contact.hpp"
#include "bake/facial_motion.hpp"
#include "bake/nonlinear_fields.hpp"
#include "muscles/attached_muscle_force.hpp"
#include "core/json_file.hpp"
#include "fem/anchor_load.hpp"
#include "fem/corotated_solve.hpp"
#include "fem/skin_solver.hpp"
#include "muscles/muscle_force.hpp"
#include "muscles/skin_geometry.hpp"

#include <algorithm>
#include <memory>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <sstream>

namespace mimik {

namespace {

constexpr double kMaxResidual = 1e-6;


// The elements the mandible's motions are corotated on: those with a node on
// tissue (a spring) or held. Skin over no tissue is held by the linear
// membrane's rotation stiffness alone (james: 190 elements of the neck above
// its cut); corotated it would swing as a mechanism.
std::vector<uint8_t> supported_elements(const HeadModel& head) {
    std::vector<uint8_t> supported(static_cast<size_t>(head.V.rows()), 0), out(static_cast<size_t>(head.F.rows()), 0);
    for (const Spring& s : head.springs)
        if (s.node >= 0 && s.node < head.V.rows()) supported[static_cast<size_t>(s.node)] = 1;
    for (size_t v = 0; v < head.rigid.size() && v < supported.size(); ++v)
        if (head.rigid[v]) supported[v] = 1;
    for (Eigen::Index f = 0; f < head.F.rows(); ++f)
        out[static_cast<size_t>(f)] = supported[static_cast<size_t>(head.F(f, 0))] ||
                                      supported[static_cast<size_t>(head.F(f, 1))] ||
                                      supported[static_cast<size_t>(head.F(f, 2))];
    return out;
}

// The mandible's rigid motions corotated on `solver` from their linear
// solutions (BakeOptions::corotated_jaw), one block per step; the log says how
// each converged.
void corotate_jaw(const HeadModel& head, const fem::SkinSolver& solver, const std::vector<fem::Load>& loads,
                  std::vector<fem::Solution>& solutions, const std::vector<size_t>& which,
                  const std::vector<std::string>& names, Progress& progress) {
    if (which.empty()) return;
    std::vector<fem::Load> l;
    std::vector<fem::Solution> first;
    for (size_t i : which) {
        l.push_back(loads[i]);
        first.push_back(solutions[i]);
    }
    const std::vector<fem::CorotatedSolution> c = fem::corotated_solve(solver, l, first, supported_elements(head));
    for (size_t k = 0; k < which.size(); ++k) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "%s corotated: %d steps, last change %.5f mm, %d of %ld elements, largest element rotation %.1f deg",
                      names[k].c_str(), c[k].iterations, c[k].last_change_mm, c[k].corotated_elements,
                      long(head.F.rows()), c[k].max_rotation_deg);
        progress.info(buf);
        if (!c[k].converged)
            throw Error(ErrorKind::Numerical, head.source + ": the corotated solve of " + names[k] +
                                                  " did not settle (" + std::to_string(c[k].iterations) +
                                                  " steps, last change " + std::to_string(c[k].last_change_mm) + " mm)");
        solutions[which[k]] = c[k].solution;
    }
}

// The jaw's rigid movements other than the opening that the bake solves, each
// with its field (reference 0: none of the FACS table's units uses it).
// The mandible's rigid motion a movement field is solved at: the thrust and
// the sideways moves at their references; false for the others (lips_closed
// is the opening behind tied lips less the free one, no move of its own).
bool reference_move(const ExpressionBake& b, const JawMoveField& f, MandibleMove& move) {
    if (&f == &b.jaw_forward) move = jaw_protrusion(b.jaw_axis, f.reference);
    else if (&f == &b.jaw_left) move = jaw_laterotrusion(b.jaw_axis, f.reference);
    else if (&f == &b.jaw_right) move = jaw_laterotrusion(b.jaw_axis, -f.reference);
    else return false;
    return true;
}

std::vector<std::pair<JawMoveField*, MandibleMove>> rigid_jaw_moves(ExpressionBake& b) {
    std::vector<std::pair<JawMoveField*, MandibleMove>> moves;
    if (!b.has_jaw) return moves;
    for (JawMoveField* f : {&b.jaw_forward, &b.jaw_left, &b.jaw_right}) {
        MandibleMove move;
        if (f->baked() && reference_move(b, *f, move)) moves.push_back({f, move});
    }
    return moves;
}

// Where the solution of load i goes: the muscles in bake order, the jaw, then
// the rigid movements of rigid_jaw_moves.
struct FieldSlot {
    std::string name;
    Eigen::MatrixXd* field;
    Eigen::VectorXd* coefficients;
};
std::vector<FieldSlot> field_slots(ExpressionBake& b) {
    std::vector<FieldSlot> slots;
    for (size_t m = 0; m < b.muscles.size(); ++m) slots.push_back({b.muscle_names[m], nullptr, nullptr});
    if (b.has_jaw) slots.push_back({"jaw", &b.jaw_field, &b.jaw_coefficients});
    for (auto& [f, move] : rigid_jaw_moves(b)) slots.push_back({f->name, &f->field, &f->coefficients});
    return slots;
}

// The unit fields (muscles, then the jaw) whose lips cross are solved again
// with the lips tied (bake/lip_contact.hpp), and so is the jaw's opening for AU
// 8's field: the jaw opened behind tied lips less the jaw's field as stored,
// scaled to lips_closed.reference (a head without a mouth cut has no lips to
// close: that field stays unbaked). One factorisation of the tied skin for all.
void solve_tied_lips(const HeadModel& head, const BakeOptions& options, const std::vector<fem::Load>& loads,
                     ExpressionBake& b, Progress& progress) {
    const std::vector<FieldSlot> slots = field_slots(b);
    auto field_of = [&](size_t i) -> const Eigen::MatrixXd& {
        return slots[i].field ? *slots[i].field : b.muscle_fields[i];
    };
    // The jaw's thrust and sideways moves slide the lower lip along the upper
    // one (the lips' wet contact has next to no friction: ARKit's reference
    // shapes move the upper lip 0.3 and 1.7 mm where the lower moves 9.6 and
    // 7.9): a tie would glue the lips and drag the upper lip with the jaw, so
    // these keep their free solutions and the log says how far the lips overlap.
    const size_t jaw_load = b.muscles.size(), first_move = jaw_load + (b.has_jaw ? 1 : 0);
    std::vector<size_t> pressed;
    std::ostringstream sliding;
    for (size_t i = 0; i < loads.size(); ++i) {
        const double crossing = lip_crossing_mm(head, field_of(i));
        if (crossing <= kLipCrossingToleranceMm) continue;
        if (i < first_move) {
            pressed.push_back(i);
        } else {
            char mm[32];
            std::snprintf(mm, sizeof mm, " %.1f mm", crossing);
            sliding << (sliding.tellp() > 0 ? ", " : "") << slots[i].name << mm;
        }
    }
    if (sliding.tellp() > 0)
        progress.info("the lower lip slides over the upper one (kept free, not tied): " + sliding.str());
    const SkinCut* mouth = mouth_cut(head);
    if (b.lips_closed.baked() && !(mouth && !mouth->pairs.empty() && b.has_jaw)) {
        progress.info(head.source + " has no mouth cut: no field closes its lips (" + b.lips_closed.name +
                      ", AU 8, is not baked)");
        b.lips_closed.reference = 0;
    }
    const bool closing = b.lips_closed.baked();
    if (pressed.empty() && !closing) return;
    progress.begin("lip contact", 0);
    const fem::SkinSolver tied(lips_tied_model(head), options.solver);
    std::vector<fem::Load> again;
    for (size_t i : pressed) again.push_back(loads[i]);
    if (closing) again.push_back(loads[jaw_load]);
    std::vector<fem::Solution> sol = tied.solve(again);
    // the jaw's opening behind tied lips (and the jaw itself, if its lips
    // crossed) corotated like its free solve, so that lips_closed, their
    // difference, holds no part of the linear energy's rotation term
    if (options.corotated_jaw && b.has_jaw) {
        std::vector<size_t> which;
        for (size_t k = 0; k < sol.size(); ++k)
            if (k == pressed.size() || pressed[k] == jaw_load) which.push_back(k);
        corotate_jaw(head, tied, again, sol, which, std::vector<std::string>(which.size(), "jaw (lips tied)"), progress);
    }
    for (size_t k = 0; k < sol.size(); ++k)
        if (!sol[k].displacement.allFinite() || sol[k].residual > kMaxResidual)
            throw Error(ErrorKind::Numerical, head.source + ": the lips-tied solve of " +
                                                  (k < pressed.size() ? slots[pressed[k]].name : std::string("jaw")) +
                                                  " has residual " + std::to_string(sol[k].residual));
    std::ostringstream names;
    for (size_t k = 0; k < pressed.size(); ++k) {
        const size_t i = pressed[k];
        b.residuals[i] = sol[k].residual;
        if (slots[i].field) {
            *slots[i].field = sol[k].displacement;
            *slots[i].coefficients = sol[k].coefficients;
        } else {
            b.muscle_fields[i] = sol[k].displacement;
            b.muscle_coefficients[i] = sol[k].coefficients;
        }
        b.lips_pressed.push_back(slots[i].name);
        names << (k ? ", " : "") << slots[i].name;
    }
    std::string done = std::to_string(pressed.size()) + " fields press the lips together, solved with the lips tied" +
                       (pressed.empty() ? "" : ": " + names.str());
    if (closing) {
        const fem::Solution& s = sol.back();
        b.residuals.push_back(s.residual);
        const double share = b.lips_closed.reference / b.jaw_axis.reference_deg;
        b.lips_closed.field = share * (s.displacement - b.jaw_field);
        b.lips_closed.coefficients = share * (s.coefficients - b.jaw_coefficients);
        done += "; " + b.lips_closed.name + ": the jaw opened behind tied lips less its field";
    }
    progress.end(done);
}

void solve_linear(const HeadModel& head, const BakeOptions& options, ExpressionBake& b, Progress& progress) {
    progress.begin("factorise", 0);
    const fem::SkinSolver solver(fem::skin_model(head), options.solver);
    {
        std::ostringstream s;
        s << solver.stats().unknowns << " unknowns, nnz(L) " << solver.stats().factor_nonzeros << ", "
          << solver.stats().factorization_seconds << " s";
        progress.end(s.str());
    }

    progress.begin("solve", 0);
    std::vector<fem::Load> loads;
    for (const Eigen::MatrixXd& f : b.muscle_forces) {
        fem::Load l;
        l.force = f;
        loads.push_back(std::move(l));
    }
    if (b.has_jaw) {
        const JawMotion motion = jaw_motion(head, b.jaw_axis, b.jaw_axis.reference_deg);
        fem::Load l;
        l.force = solver.anchor_load(motion.anchor_displacement);
        l.prescribed = motion.node_displacement;  // read at held (rigid) nodes only
        loads.push_back(std::move(l));
    }
    for (const auto& [f, move] : rigid_jaw_moves(b)) {
        const JawMotion motion = jaw_motion(head, move);
        fem::Load l;
        l.force = solver.anchor_load(motion.anchor_displacement);
        l.prescribed = motion.node_displacement;
        loads.push_back(std::move(l));
    }
    const std::vector<FieldSlot> slots = field_slots(b);
    std::vector<fem::Solution> solutions = solver.solve(loads);
    if (options.corotated_jaw) {
        std::vector<size_t> which;
        std::vector<std::string> names;
        for (size_t i = b.muscles.size(); i < solutions.size(); ++i) {
            which.push_back(i);
            names.push_back(slots[i].name);
        }
        corotate_jaw(head, solver, loads, solutions, which, names, progress);
    }
    b.stats = solver.stats();
    for (size_t i = 0; i < solutions.size(); ++i) {
        const fem::Solution& s = solutions[i];
        b.residuals.push_back(s.residual);
        const std::string& what = slots[i].name;
        if (!s.displacement.allFinite())
            throw Error(ErrorKind::Numerical, head.source + ": the field of " + what + " is not finite");
        if (s.residual > kMaxResidual)
            throw Error(ErrorKind::Numerical, head.source + ": the solve of " + what + " has residual " +
                                                  std::to_string(s.residual) + " (> 1e-6)");
        if (slots[i].field) {
            *slots[i].field = s.displacement;
            *slots[i].coefficients = s.coefficients;
        } else {
            b.muscle_fields.push_back(s.displacement);
            b.muscle_coefficients.push_back(s.coefficients);
        }
    }
    {
        std::ostringstream s;
        double worst = 0;
        for (double r : b.residuals) worst = std::max(worst, r);
        s << loads.size() << " fields in one block, " << b.stats.solve_seconds << " s, max residual " << worst;
        progress.end(s.str());
    }
    solve_tied_lips(head, options, loads, b, progress);
}

// The nonlinear skin: every field by Newton at full intensity; muscle forces
// follow the deformed surface (muscle_force at the deformed positions).
void solve_nonlinear(const HeadModel& head, const SkinGeometry& geometry, const BakeOptions& options,
                     ExpressionBake& b, Progress& progress) {
    (void)geometry;
    progress.begin("solve", static_cast<long>(b.muscles.size()) + (b.has_jaw ? 1 : 0));
    std::vector<MuscleForceAt> forces;
    for (const PlacedMuscle& m : b.muscles) {
        // the pull stays on the skin it was put on (muscles/attached_muscle_force.hpp)
        auto attached = std::make_shared<const AttachedMuscleForce>(head, m);
        forces.push_back([attached](const Eigen::MatrixXd& V) { return (*attached)(V); });
    }
    // the jaw field at full intensity: the largest opening (JawAxis::max_deg);
    // smaller angles scale it (the blend formula), the metadata says so
    if (b.has_jaw) b.jaw_axis.reference_deg = b.jaw_axis.max_deg;
    // The nonlinear skin knows no lip contact yet: no field closes the lips.
    if (b.lips_closed.baked()) {
        progress.warn("the nonlinear skin has no lip contact: " + b.lips_closed.name +
                      " (AU 8, lips toward each other) is not baked");
        b.lips_closed.reference = 0;
    }
    std::vector<std::pair<std::string, MandibleMove>> moves;
    for (const auto& [field, move] : rigid_jaw_moves(b)) moves.push_back({field->name, move});
    const NonlinearFields f = solve_nonlinear_fields(head, b.muscle_names, forces, b.has_jaw ? &b.jaw_axis : nullptr,
                                                     b.jaw_axis.reference_deg, options.threads, progress, moves);
    b.skin = "nonlinear";
    b.stats.backend = "Newton, CHOLMOD refactorised";
    b.stats.nodes = head.V.rows();
    b.stats.unknowns = f.unknowns;
    b.stats.solve_seconds = f.seconds;
    auto keep = [&](const fem::NonlinearSolution& s, const std::string& what) {
        if (!s.displacement.allFinite())
            throw Error(ErrorKind::Numerical, head.source + ": the field of " + what + " is not finite");
        if (s.residual > kMaxResidual)
            throw Error(ErrorKind::Numerical, head.source + ": the Newton solve of " + what + " ends at residual " +
                                                  std::to_string(s.residual) + " (> 1e-6)");
        b.residuals.push_back(s.residual);
        b.residual_histories.push_back(s.residual_history);
    };
    for (size_t i = 0; i < f.muscles.size(); ++i) {
        keep(f.muscles[i], b.muscle_names[i]);
        b.muscle_fields.push_back(f.muscles[i].displacement);
        b.muscle_coefficients.push_back(f.muscles[i].coefficients);
    }
    if (b.has_jaw) {
        keep(f.jaw, "the jaw");
        b.jaw_field = f.jaw.displacement;
        b.jaw_coefficients = f.jaw.coefficients;
    }
    const auto rigid = rigid_jaw_moves(b);
    for (size_t i = 0; i < rigid.size() && i < f.moves.size(); ++i) {
        keep(f.moves[i], rigid[i].first->name);
        rigid[i].first->field = f.moves[i].displacement;
        rigid[i].first->coefficients = f.moves[i].coefficients;
    }
    std::ostringstream s;
    double worst = 0;
    int factorisations = f.jaw.iterations;
    for (const auto& m : f.muscles) factorisations += m.iterations;
    for (const auto& m : f.moves) factorisations += m.iterations;
    for (double r : b.residuals) worst = std::max(worst, r);
    s << b.residuals.size() << " fields by Newton, " << factorisations << " factorisations, " << f.seconds
      << " s, max residual " << worst;
    progress.end(s.str());
}

}  // namespace

int ExpressionBake::muscle_index(const std::string& name) const {
    for (size_t i = 0; i < muscle_names.size(); ++i)
        if (muscle_names[i] == name) return int(i);
    return -1;
}

std::vector<std::pair<const JawMoveField*, double>> ExpressionBake::jaw_move_terms(const FieldRecipe& r) const {
    std::vector<std::pair<const JawMoveField*, double>> terms;
    if (!has_jaw) return terms;
    auto add = [&](const JawMoveField& f, double amount) {
        if (amount != 0 && f.baked()) terms.push_back({&f, amount / f.reference});
    };
    add(jaw_forward, r.jaw_forward_mm);
    add(r.jaw_lateral_mm > 0 ? jaw_left : jaw_right, std::abs(r.jaw_lateral_mm));
    add(lips_closed, r.lips_closed_jaw_deg);
    return terms;
}

double ExpressionBake::gaze_weight(const FieldRecipe& r, size_t k) const {
    for (int c = 0; c < 4; ++c) {
        if (gaze_names[k] == gaze_field_name('l', c)) return r.gaze_l[size_t(c)];
        if (gaze_names[k] == gaze_field_name('r', c)) return r.gaze_r[size_t(c)];
    }
    return 0.0;
}

double ExpressionBake::lip_roll_weight(const FieldRecipe& r, size_t k) const {
    for (int c = 0; c < 4; ++c)
        if (lip_roll_names[k] == lip_roll_field_name(c)) return r.lip_roll[size_t(c)];
    return 0.0;
}

FieldRecipe recipe_of(const Activation& a) {
    FieldRecipe r;
    r.muscles = a.muscles;
    r.jaw_deg = a.jaw_deg;
    r.lid_l = a.lid_l;
    r.lid_r = a.lid_r;
    r.jaw_forward_mm = a.jaw_forward_mm;
    r.jaw_lateral_mm = a.jaw_lateral_mm;
    r.lips_closed_jaw_deg = a.lips_closed_jaw_deg;
    r.gaze_l = a.gaze_l;
    r.gaze_r = a.gaze_r;
    r.lip_roll = a.lip_roll;
    r.puff_mm = a.puff_mm;
    r.tongue_out_mm = a.tongue_out_mm;
    return r;
}

Eigen::MatrixXd ExpressionBake::field(const FieldRecipe& recipe) const {
    const Eigen::Index n = muscle_fields.empty() ? jaw_field.rows() : muscle_fields.front().rows();
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n, 3);
    for (size_t m = 0; m < muscle_fields.size(); ++m) {
        const double a = recipe.muscles.size() > Eigen::Index(m) ? recipe.muscles(Eigen::Index(m)) : 0.0;
        if (a != 0) u += a * muscle_fields[m];
    }
    if (recipe.jaw_deg != 0 && has_jaw) u += (recipe.jaw_deg / jaw_axis.reference_deg) * jaw_field;
    for (const auto& [f, share] : jaw_move_terms(recipe)) u += share * f->field;
    for (size_t e = 0; e < lid_fields.size(); ++e)
        if (lid_weight(recipe, e) != 0) u += lid_weight(recipe, e) * lid_fields[e];
    for (size_t k = 0; k < gaze_fields.size(); ++k)
        if (gaze_weight(recipe, k) != 0) u += gaze_weight(recipe, k) * gaze_fields[k];
    for (size_t k = 0; k < lip_roll_fields.size(); ++k)
        if (lip_roll_weight(recipe, k) != 0) u += lip_roll_weight(recipe, k) * lip_roll_fields[k];
    if (recipe.puff_mm != 0 && puff.baked()) u += (recipe.puff_mm / puff.reference) * puff.field;
    return u;
}

Eigen::Vector3d ExpressionBake::mandible_displacement(const FieldRecipe& r, const Eigen::Vector3d& p) const {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    if (!has_jaw) return d;
    if (r.jaw_deg != 0)
        d += (r.jaw_deg / jaw_axis.reference_deg) * (jaw_opening(jaw_axis, jaw_axis.reference_deg).apply(p) - p);
    for (const auto& [f, share] : jaw_move_terms(r)) {
        MandibleMove move;
        if (reference_move(*this, *f, move)) d += share * (move.apply(p) - p);
    }
    return d;
}

Eigen::VectorXd ExpressionBake::fibre_shortening(const Eigen::MatrixXd& u, const FieldRecipe* recipe) const {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(Eigen::Index(muscles.size()));
    for (size_t m = 0; m < muscles.size() && m < muscle_forces.size(); ++m) {
        const double work = muscles[m].force_n * fibre_length_mm(Eigen::Index(m));
        if (!(work > 0) || muscle_forces[m].rows() != u.rows()) continue;
        double w = (muscle_forces[m].array() * u.array()).sum();
        // An origin on the mandible moves with it: the fibre shortens by the
        // insertion's motion relative to it.
        if (recipe && muscles[m].type == MuscleType::Linear && muscles[m].origin_bone == 2)
            w -= Eigen::Vector3d(muscle_forces[m].colwise().sum().transpose())
                     .dot(mandible_displacement(*recipe, muscles[m].origin));
        s(Eigen::Index(m)) = w / work;
    }
    return s;
}

FieldRecipe ExpressionBake::at_fibre_length(const FieldRecipe& neural, FibreState* state) const {
    const Eigen::Index n = Eigen::Index(muscles.size());
    FieldRecipe r = neural;
    if (!force_length.enabled || shortening_per_activation.rows() != n || neural.muscles.size() != n) {
        if (state) *state = FibreState{};
        return r;
    }
    FieldRecipe others = neural;
    others.muscles = Eigen::VectorXd::Zero(n);
    const FibreState st = activation_at_fibre_length(
        force_length, neural.muscles, fibre_shortening(field(others), &others), shortening_per_activation);
    r.muscles = st.activation;
    if (state) *state = st;
    return r;
}

Eigen::VectorXd ExpressionBake::coefficients(const FieldRecipe& recipe) const {
    const Eigen::Index n = muscle_coefficients.empty() ? jaw_coefficients.size() : muscle_coefficients.front().size();
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (size_t m = 0; m < muscle_coefficients.size(); ++m) {
        const double a = recipe.muscles.size() > Eigen::Index(m) ? recipe.muscles(Eigen::Index(m)) : 0.0;
        if (a != 0) c += a * muscle_coefficients[m];
    }
    if (recipe.jaw_deg != 0 && has_jaw) c += (recipe.jaw_deg / jaw_axis.reference_deg) * jaw_coefficients;
    for (const auto& [f, share] : jaw_move_terms(recipe)) c += share * f->coefficients;
    for (size_t e = 0; e < lid_coefficients.size(); ++e)
        if (lid_weight(recipe, e) != 0) c += lid_weight(recipe, e) * lid_coefficients[e];
    for (size_t k = 0; k < gaze_coefficients.size(); ++k)
        if (gaze_weight(recipe, k) != 0) c += gaze_weight(recipe, k) * gaze_coefficients[k];
    for (size_t k = 0; k < lip_roll_coefficients.size(); ++k)
        if (lip_roll_weight(recipe, k) != 0) c += lip_roll_weight(recipe, k) * lip_roll_coefficients[k];
    if (recipe.puff_mm != 0 && puff.baked()) c += (recipe.puff_mm / puff.reference) * puff.coefficients;
    return c;
}

ExpressionBake bake_expressions(const HeadModel& head, const BakeOptions& options, Progress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    ExpressionBake b;
    b.muscle_template = load_muscle_template(options.muscles_path.empty() ? data_path("muscles.json")
                                                                          : options.muscles_path);
    b.facs = load_facs(options.facs_path.empty() ? data_path("facs.json") : options.facs_path, b.muscle_template);
    b.emotions = load_emotions(options.emotions_path.empty() ? data_path("emotions.json") : options.emotions_path,
                               b.facs);

    progress.begin("muscles", 0);
    b.muscles = place_muscles(head, b.muscle_template, options.overrides);
    const SkinGeometry geometry = skin_geometry(head.V, head.F);
    for (const PlacedMuscle& m : b.muscles) {
        b.muscle_names.push_back(m.name);
        b.muscle_forces.push_back(muscle_force(head, geometry, m));
    }
    b.has_jaw = options.jaw;
    if (b.has_jaw) {
        b.jaw_axis = place_jaw(head, b.muscle_template);
        b.jaw_axis.incisal_point =
            lower_incisal_point(head, b.jaw_axis, default_facial_motion().incisal_radius_mm);
    }
    b.jaw_forward.name = "jaw_forward";
    b.jaw_left.name = "jaw_left";
    b.jaw_right.name = "jaw_right";
    b.lips_closed.name = "lips_closed";
    if (b.has_jaw) {
        const FacsTable::JawMoveReferences ref = b.facs.jaw_move_references();
        b.jaw_forward.reference = ref.forward_mm;
        b.jaw_left.reference = b.jaw_right.reference = ref.lateral_mm;
        b.lips_closed.reference = ref.lips_closed_jaw_deg;
    }
    {
        std::ostringstream s;
        s << b.muscles.size() << " muscles placed" << (b.has_jaw ? " + jaw" : "");
        progress.end(s.str());
    }

    if (options.skin == BakeOptions::Skin::Nonlinear)
        solve_nonlinear(head, geometry, options, b, progress);
    else
        solve_linear(head, options, b, progress);
    // The openings' boundary motions (bake/eyelid_fields.hpp), each set with its own held margins.
    auto store = [&](const std::vector<EyelidField>& solved, std::vector<std::string>& names,
                     std::vector<Eigen::MatrixXd>& fields, std::vector<Eigen::VectorXd>& coefficients) {
        for (const EyelidField& f : solved) {
            names.push_back(f.name);
            fields.push_back(f.displacement);
            coefficients.push_back(f.coefficients);
            b.residuals.push_back(f.residual);
        }
    };
    auto any_unit = [&](bool (ActionUnit::*has)() const) {
        return std::any_of(b.facs.action_units.begin(), b.facs.action_units.end(),
                           [&](const ActionUnit& au) { return (au.*has)(); });
    };
    if (!head.eyes.empty()) {
        progress.begin("eyelids", 0);
        store(eyelid_fields(head, options.solver), b.lid_names, b.lid_fields, b.lid_coefficients);
        progress.end(std::to_string(b.lid_names.size()) + " eyelid closures (second factorisation)");
        if (any_unit(&ActionUnit::gazes)) {
            progress.begin("gaze", 0);
            store(gaze_fields(head, options.solver), b.gaze_names, b.gaze_fields, b.gaze_coefficients);
            progress.end(std::to_string(b.gaze_names.size()) +
                         " unit fields of the lid margins following the gaze (third factorisation)");
        }
    }
    if (mouth_cut(head) && any_unit(&ActionUnit::rolls_lips)) {
        progress.begin("lip roll", 0);
        store(lip_roll_fields(head, options.solver), b.lip_roll_names, b.lip_roll_fields, b.lip_roll_coefficients);
        progress.end(std::to_string(b.lip_roll_names.size()) +
                     " unit fields of the lip margins rolling in (another factorisation)");
    }
    b.puff.name = "puff";
    if (mouth_cut(head) && any_unit(&ActionUnit::puffs)) {
        progress.begin("puff", 0);
        const PuffField p = puff_field(head, b.muscles, b.facs.jaw_move_references().puff_mm, options.solver);
        if (p.wall_nodes > 0) {
            b.puff.reference = b.facs.jaw_move_references().puff_mm;
            b.puff.field = p.displacement;
            b.puff.coefficients = p.coefficients;
            b.residuals.push_back(p.residual);
        }
        std::ostringstream s;
        s.precision(3);
        s << "air in the closed mouth over " << p.wall_nodes << " nodes of the vestibule's wall: " << p.mm_per_kpa
          << " mm per kPa, scaled to " << b.puff.reference << " mm (another factorisation)";
        progress.end(p.wall_nodes > 0 ? s.str() : std::string("no vestibule (mouth corners, subnasale, buccinators)"));
    }

    // The force-length relation's measure of every muscle in every muscle's field.
    b.force_length = b.muscle_template.force_length;
    b.fibre_length_mm = Eigen::VectorXd::Zero(Eigen::Index(b.muscles.size()));
    for (size_t m = 0; m < b.muscles.size(); ++m)
        b.fibre_length_mm(Eigen::Index(m)) = fibre_length_mm(b.muscles[m], head.V, b.muscle_forces[m]);
    b.shortening_per_activation.resize(Eigen::Index(b.muscles.size()), Eigen::Index(b.muscles.size()));
    for (size_t k = 0; k < b.muscle_fields.size(); ++k)
        b.shortening_per_activation.col(Eigen::Index(k)) = b.fibre_shortening(b.muscle_fields[k]);

    if (mouth_cut(head) && any_unit(&ActionUnit::shows_tongue)) {
        b.tongue_reference = b.facs.jaw_move_references().tongue_out_mm;
        b.tongue_lift_mm = b.facs.jaw_move_references().tongue_lift_mm;
    }

    // The recipes at their fibres' lengths, and the most shortened fibre for the log.
    struct Shortest {
        double s = 0, factor = 1;
        std::string muscle, where;
        int sweeps = 0;
    } most;
    auto at_length = [&](const FieldRecipe& neural, const std::string& where) {
        FibreState st;
        FieldRecipe r = b.at_fibre_length(neural, &st);
        most.sweeps = std::max(most.sweeps, st.sweeps);
        for (Eigen::Index m = 0; m < st.shortening.size(); ++m)
            if (neural.muscles(m) > 0 && st.shortening(m) > most.s) {
                most.s = st.shortening(m);
                most.factor = r.muscles(m) / neural.muscles(m);
                most.muscle = b.muscle_names[size_t(m)];
                most.where = where;
            }
        return r;
    };
    if (b.force_length.enabled) progress.begin("force-length", 0);
    for (const ActionUnit& au : b.facs.action_units) {
        // A sideways unit has no field of both sides (its side is the direction:
        // the blendshapes' L30 / R30).
        if (au.sideways()) continue;
        // AU 8 without its field (no mouth cut, the nonlinear skin) is not baked.
        if (au.lips_closed_jaw_deg != 0 && !b.lips_closed.baked()) continue;
        // Nor the lips' roll without the lips' margins, nor the puff without its field.
        if (au.rolls_lips() && b.lip_roll_names.empty()) continue;
        if (au.puffs() && !b.puff.baked()) continue;
        if (au.shows_tongue() && b.tongue_reference == 0) continue;  // no tongue without a mouth cut
        EmotionTerm full;
        full.au = au.number;
        full.intensity = 1.0;
        b.au_names.push_back(au.id());
        b.au_recipes.push_back(at_length(recipe_of(terms_activation({full}, b.facs, b.muscle_names, b.has_jaw)),
                                         au.id()));
        b.au_fields.push_back(b.field(b.au_recipes.back()));
    }
    for (const Emotion& e : b.emotions.emotions) {
        const bool jaw = b.has_jaw && (e.jaw || options.jaw_in_emotions);
        b.emotion_names.push_back(e.name);
        Activation a = e.explicit_muscles ? emotion_activation(e, b.facs, b.muscle_names)
                                          : terms_activation(e.terms, b.facs, b.muscle_names, jaw);
        if (!b.has_jaw) a.jaw_deg = 0;
        b.emotion_recipes.push_back(e.explicit_muscles ? recipe_of(a) : at_length(recipe_of(a), e.name));
        b.emotion_fields.push_back(b.field(b.emotion_recipes.back()));
    }
    if (b.force_length.enabled) {
        std::ostringstream s;
        s.precision(3);
        s << "activations at the fibres' lengths (at most " << most.sweeps << " sweeps)";
        if (!most.muscle.empty())
            s << "; the most shortened fibre: " << most.muscle << " in " << most.where << ", " << 100 * most.s
              << " %, force " << most.factor << " of its activation";
        // What the relation bounds: the fibres that their own unit field, at
        // full force and without it, would shorten past zero force.
        std::string past;
        for (Eigen::Index m = 0; m < b.shortening_per_activation.rows(); ++m)
            if (b.shortening_per_activation(m, m) > 1 - b.force_length.min_length) {
                std::ostringstream one;
                one << std::fixed;
                one.precision(0);
                one << b.muscle_names[size_t(m)] << " " << 100 * b.shortening_per_activation(m, m) << " %";
                past += (past.empty() ? "" : ", ") + one.str();
            }
        if (!past.empty())
            s << "; past zero force (" << 100 * (1 - b.force_length.min_length)
              << " %) in their own fields at full force without the relation: " << past;
        progress.end(s.str());
    }
    b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
}

}  // namespace mimik
