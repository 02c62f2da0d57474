#include "fem/nonlinear_skin_solver.hpp"

#include "core/error.hpp"
#include "core/parallel_for.hpp"
#include "fem/anchor_load.hpp"
#include "fem/material_tensor.hpp"
#include "fem/nodal_interpolant.hpp"
#include "fem/restraint_check.hpp"
#include "fem/spring_energy.hpp"
#include "fem/validate_skin_model.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

namespace mimik::fem {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kElementBlock = 36 * 36;
constexpr double kRoundOffResidual = 1e-7;
constexpr double kChordContraction = 0.5;  // chord steps continue while each halves the residual

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Eigen::MatrixXd rest_positions(const SkinModel& m) {
    if (m.X.size() != 0) return m.X;
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(m.UV.rows(), 3);
    X.leftCols(2) = m.UV;
    return X;
}

// value index of (row, col) (row >= col) in a compressed lower-triangle matrix, or -1
int slot_of(const Eigen::SparseMatrix<double>& L, int row, int col) {
    const int* begin = L.innerIndexPtr() + L.outerIndexPtr()[col];
    const int* end = L.innerIndexPtr() + L.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    if (it == end || *it != row) return -1;
    return static_cast<int>(it - L.innerIndexPtr());
}

}  // namespace

Eigen::Matrix3d RigidMotion::rotation(double lambda) const {
    if (angle_rad == 0 || lambda == 0) return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(lambda * angle_rad, axis.normalized()).toRotationMatrix();
}

Eigen::Vector3d RigidMotion::apply(const Eigen::Vector3d& p, double lambda) const {
    return rotation(lambda) * (p - pivot) + pivot + lambda * translation;
}

struct NonlinearSkinSolver::Work {
    std::unique_ptr<SparseFactor> factor;
    bool analyzed = false;
};

struct NonlinearSkinSolver::Assembly {
    double energy = 0;
    double scale = 0;             // ||F|| + ||grad E_int|| over every DOF
    Eigen::VectorXd grad;         // 3 * #dofs: dPi/dx
    Eigen::VectorXd values;       // tangent values in the pattern
    Eigen::VectorXd held_product; // #free: K_free,held * held_step
};

NonlinearSkinSolver::NonlinearSkinSolver(const SkinModel& model, const RigidBodies& bodies,
                                         const NonlinearOptions& options)
    : model_(model),
      dofs_((validate_skin_model(model), model.UV), model.F, model.seam),
      bodies_(bodies),
      options_(options) {
    const auto t0 = Clock::now();
    const int nv = dofs_.nodes();
    const int nf = dofs_.elements();
    const int ns = dofs_.scalar_dofs();
    if (!bodies_.node_body.empty() && static_cast<int>(bodies_.node_body.size()) != nv)
        fail_input("rigid bodies", "node_body", "must have #V = " + std::to_string(nv) + " entries or none",
                   std::to_string(bodies_.node_body.size()));
    if (!bodies_.spring_body.empty() && bodies_.spring_body.size() != model_.springs.size())
        fail_input("rigid bodies", "spring_body",
                   "must have #springs = " + std::to_string(model_.springs.size()) + " entries or none",
                   std::to_string(bodies_.spring_body.size()));
    const Eigen::MatrixXd X = rest_positions(model_);

    held_ = held_dofs(model_, dofs_);
    check_restraint(model_, X, dofs_, held_.mask);
    order_ = unknown_order(dofs_, held_.held);
    rest_ = nodal_interpolant(dofs_, X);

    elements_.resize(nf);
    for (int e = 0; e < nf; ++e)
        elements_[e] = shell_element(dofs_, rest_, e, element_material(model_, e));
    for (std::size_t j = 0; j < model_.springs.size(); ++j)
        spring_direction(model_.springs, X, static_cast<int>(j));  // checks node, stiffnesses and length
    rest_X_ = X;

    // body of every held unknown: that of the node owning its scalar DOF
    std::vector<int> scalar_node(ns, 0);
    for (int v = nv - 1; v >= 0; --v)
        for (int k = 0; k < 3; ++k) scalar_node[dofs_.value_dof(v) + k] = v;
    for (int e = 0; e < dofs_.edges(); ++e) scalar_node[dofs_.edge_dof(e)] = dofs_.edge_nodes(e).first;
    held_body_.resize(order_.held_unknowns.size());
    for (std::size_t p = 0; p < order_.held_unknowns.size(); ++p) {
        const int v = scalar_node[order_.held_unknowns[p] / 3];
        held_body_[p] = bodies_.node_body.empty() ? 0 : bodies_.node_body[v];
    }

    // The tangent's pattern: every pair of free unknowns of an element (x, y
    // and z couple) and the spring blocks.
    const int n_free = static_cast<int>(order_.free_unknowns.size());
    std::vector<Eigen::Triplet<double>> pattern;
    pattern.reserve(static_cast<std::size_t>(nf) * 700);
    auto element_unknowns = [&](int e, int* free) {
        const Eigen::Matrix<int, 12, 1> d = dofs_.element_dofs(e);
        for (int i = 0; i < 12; ++i)
            for (int c = 0; c < 3; ++c) free[3 * i + c] = order_.unknown_index[3 * d[i] + c];
    };
    int f36[36];
    for (int e = 0; e < nf; ++e) {
        element_unknowns(e, f36);
        for (int a = 0; a < 36; ++a)
            for (int b = 0; b < 36; ++b)
                if (f36[a] >= 0 && f36[b] >= 0 && f36[a] >= f36[b]) pattern.emplace_back(f36[a], f36[b], 0.0);
    }
    for (const Spring& s : model_.springs) {
        const int d = dofs_.value_dof(s.node);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                const int i = order_.unknown_index[3 * d + a], j = order_.unknown_index[3 * d + b];
                if (i >= 0 && j >= 0 && i >= j) pattern.emplace_back(i, j, 0.0);
            }
    }
    // ties: the same coordinate of the two value DOFs
    auto tie_unknowns = [&](std::size_t t, int c, int* u) {
        const int da = dofs_.value_dof(model_.ties[t].first), db = dofs_.value_dof(model_.ties[t].second);
        u[0] = order_.unknown_index[3 * da + c];
        u[1] = order_.unknown_index[3 * db + c];
    };
    for (std::size_t t = 0; t < model_.ties.size(); ++t)
        for (int c = 0; c < 3; ++c) {
            int u[2];
            tie_unknowns(t, c, u);
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b)
                    if (u[a] >= 0 && u[b] >= 0 && u[a] >= u[b]) pattern.emplace_back(u[a], u[b], 0.0);
        }
    for (int i = 0; i < n_free; ++i) pattern.emplace_back(i, i, 0.0);
    pattern_.resize(n_free, n_free);
    pattern_.setFromTriplets(pattern.begin(), pattern.end());
    pattern_.makeCompressed();
    std::vector<Eigen::Triplet<double>>().swap(pattern);

    element_slot_.assign(static_cast<std::size_t>(nf) * kElementBlock, -1);
    for (int e = 0; e < nf; ++e) {
        element_unknowns(e, f36);
        int* slot = element_slot_.data() + static_cast<std::size_t>(e) * kElementBlock;
        for (int a = 0; a < 36; ++a)
            for (int b = 0; b < 36; ++b)
                if (f36[a] >= 0 && f36[b] >= 0 && f36[a] >= f36[b]) slot[36 * a + b] = slot_of(pattern_, f36[a], f36[b]);
    }
    spring_slot_.assign(model_.springs.size() * 9, -1);
    for (std::size_t j = 0; j < model_.springs.size(); ++j) {
        const int d = dofs_.value_dof(model_.springs[j].node);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                const int i = order_.unknown_index[3 * d + a], k = order_.unknown_index[3 * d + b];
                if (i >= 0 && k >= 0 && i >= k) spring_slot_[9 * j + 3 * a + b] = slot_of(pattern_, i, k);
            }
    }
    tie_slot_.assign(model_.ties.size() * 12, -1);
    for (std::size_t t = 0; t < model_.ties.size(); ++t)
        for (int c = 0; c < 3; ++c) {
            int u[2];
            tie_unknowns(t, c, u);
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b)
                    if (u[a] >= 0 && u[b] >= 0 && u[a] >= u[b])
                        tie_slot_[12 * t + 4 * c + 2 * a + b] = slot_of(pattern_, u[a], u[b]);
        }
    shared_ = std::make_unique<Work>();
    position_scale_ = std::max(X.cwiseAbs().maxCoeff(), 1e-300);
    analysis_seconds_ = seconds_since(t0);
}

NonlinearSkinSolver::~NonlinearSkinSolver() = default;

Eigen::VectorXd NonlinearSkinSolver::with_held(const Eigen::VectorXd& x, const NonlinearLoad& load,
                                               double lambda) const {
    Eigen::VectorXd y = x;
    // The held DOFs of a node on body b: rest coefficients moved rigidly (values
    // by the full motion, slopes by its rotation).
    std::vector<Eigen::Matrix3d> R(load.bodies.size());
    for (std::size_t b = 0; b < load.bodies.size(); ++b) R[b] = load.bodies[b].rotation(lambda);
    for (std::size_t p = 0; p < order_.held_unknowns.size(); ++p) {
        const int u = order_.held_unknowns[p];
        const int s = u / 3, c = u % 3;
        const int body = held_body_[p];
        if (body < 0 || body >= static_cast<int>(load.bodies.size())) {
            y[u] = rest_[u];
            continue;
        }
        y[u] = (R[body] * rest_.segment<3>(3 * s))[c];
    }
    // translations and pivots: value DOFs only
    for (int v = 0; v < dofs_.nodes(); ++v) {
        if (dofs_.master(v) != v || !held_.held_value[v]) continue;
        const int s = dofs_.value_dof(v);
        const int body = bodies_.node_body.empty() ? 0 : bodies_.node_body[v];
        if (body < 0 || body >= static_cast<int>(load.bodies.size())) continue;
        const Eigen::Vector3d p = load.bodies[body].apply(rest_.segment<3>(3 * s), lambda);
        for (int c = 0; c < 3; ++c) y[3 * s + c] = p[c];
    }
    return y;
}

Eigen::MatrixXd NonlinearSkinSolver::positions(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd P(dofs_.nodes(), 3);
    for (int v = 0; v < dofs_.nodes(); ++v) P.row(v) = x.segment<3>(3 * dofs_.value_dof(v)).transpose();
    return P;
}

Eigen::MatrixXd NonlinearSkinSolver::follower_forces(const Eigen::VectorXd& x, const NonlinearLoad& load) const {
    if (!load.follower) return Eigen::MatrixXd();
    Eigen::MatrixXd f = load.follower(positions(x));
    if (f.rows() != dofs_.nodes() || f.cols() != 3)
        fail_input("nonlinear load", "follower", "must return #V x 3 forces", std::to_string(f.rows()));
    return f;
}

void NonlinearSkinSolver::assemble(const Eigen::VectorXd& x, const NonlinearLoad& load, double lambda,
                                   const Eigen::MatrixXd* follower, Assembly& out, bool want_tangent,
                                   const Eigen::VectorXd* held_step, bool convex) const {
    const int nf = dofs_.elements();
    const Eigen::Index n_all = x.size();
    out.energy = 0;
    out.grad = Eigen::VectorXd::Zero(n_all);
    if (want_tangent) out.values = Eigen::VectorXd::Zero(pattern_.nonZeros());
    if (held_step) out.held_product = Eigen::VectorXd::Zero(pattern_.rows());
    Vector36d g;
    Matrix36d H;
    Matrix12x3d xe;
    Eigen::Matrix<double, 36, 1> step_e;
    for (int e = 0; e < nf; ++e) {
        const Eigen::Matrix<int, 12, 1> d = dofs_.element_dofs(e);
        for (int i = 0; i < 12; ++i)
            for (int c = 0; c < 3; ++c) xe(i, c) = x[3 * d[i] + c];
        out.energy += shell_energy(elements_[e], xe, &g, want_tangent ? &H : nullptr, convex);
        for (int i = 0; i < 12; ++i) out.grad.segment<3>(3 * d[i]) += g.segment<3>(3 * i);
        if (!want_tangent) continue;
        const int* slot = element_slot_.data() + static_cast<std::size_t>(e) * kElementBlock;
        double* values = out.values.data();
        for (int a = 0; a < 36; ++a)
            for (int b = 0; b < 36; ++b)
                if (slot[36 * a + b] >= 0) values[slot[36 * a + b]] += H(a, b);
        if (held_step) {
            bool any = false;
            for (int i = 0; i < 12; ++i)
                for (int c = 0; c < 3; ++c) {
                    step_e[3 * i + c] = (*held_step)[3 * d[i] + c];
                    any = any || step_e[3 * i + c] != 0;
                }
            if (any) {
                const Vector36d p = H * step_e;
                for (int i = 0; i < 12; ++i)
                    for (int c = 0; c < 3; ++c) {
                        const int f = order_.unknown_index[3 * d[i] + c];
                        if (f >= 0) out.held_product[f] += p[3 * i + c];
                    }
            }
        }
    }
    // springs, anchors carried by their body
    for (std::size_t j = 0; j < model_.springs.size(); ++j) {
        const Spring& s = model_.springs[j];
        const int body = bodies_.spring_body.empty() ? 0 : bodies_.spring_body[j];
        const bool moving = body >= 0 && body < static_cast<int>(load.bodies.size());
        const Eigen::Vector3d X = rest_X_.row(s.node).transpose();
        const Eigen::Vector3d anchor = moving ? load.bodies[body].apply(s.anchor, lambda) : s.anchor;
        const Eigen::Vector3d rest = moving ? load.bodies[body].apply(X, lambda) : X;
        const int d = dofs_.value_dof(s.node);
        Eigen::Vector3d gs;
        Eigen::Matrix3d Hs;
        out.energy += spring_energy(x.segment<3>(3 * d), anchor, rest, s.stiffness, s.shear, &gs,
                                    want_tangent ? &Hs : nullptr, convex);
        out.grad.segment<3>(3 * d) += gs;
        if (want_tangent)
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    if (spring_slot_[9 * j + 3 * a + b] >= 0) out.values[spring_slot_[9 * j + 3 * a + b]] += Hs(a, b);
    }
    // ties: k [I -I; -I I] on the two value DOFs
    for (std::size_t t = 0; t < model_.ties.size(); ++t) {
        const auto [va, vb] = model_.ties[t];
        const int da = dofs_.value_dof(va), db = dofs_.value_dof(vb);
        if (da == db) continue;  // one node after seam ties: no relative motion
        const double k = model_.tie_stiffness;
        Eigen::Vector3d gt;
        out.energy += tie_energy(x.segment<3>(3 * da), x.segment<3>(3 * db),
                                 (rest_X_.row(va) - rest_X_.row(vb)).transpose(), k, &gt);
        out.grad.segment<3>(3 * da) += gt;
        out.grad.segment<3>(3 * db) -= gt;
        if (!want_tangent) continue;
        for (int c = 0; c < 3; ++c) {
            const int* slot = tie_slot_.data() + 12 * t + 4 * c;
            const double h[4] = {k, -k, -k, k};  // (a, a), (a, b), (b, a), (b, b)
            for (int q = 0; q < 4; ++q)
                if (slot[q] >= 0) out.values[slot[q]] += h[q];
            if (held_step) {
                const int u[2] = {order_.unknown_index[3 * da + c], order_.unknown_index[3 * db + c]};
                const double step[2] = {(*held_step)[3 * da + c], (*held_step)[3 * db + c]};
                for (int a = 0; a < 2; ++a)
                    if (u[a] >= 0 && u[1 - a] < 0) out.held_product[u[a]] += -k * step[1 - a];
            }
        }
    }
    const double internal = out.grad.norm();
    // loads: dead forces and the follower forces of this iterate, on the value DOFs
    double load_norm = 0;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n_all);
    for (const Eigen::MatrixXd* F : {&load.force, follower}) {
        if (!F || F->size() == 0) continue;
        if (F->rows() != dofs_.nodes() || F->cols() != 3)
            fail_input("nonlinear load", "force", "must be #V x 3 (#V = " + std::to_string(dofs_.nodes()) + ")",
                       std::to_string(F->rows()) + " x " + std::to_string(F->cols()));
        for (int v = 0; v < dofs_.nodes(); ++v)
            for (int c = 0; c < 3; ++c) f[3 * dofs_.value_dof(v) + c] += lambda * (*F)(v, c);
    }
    load_norm = f.norm();
    out.energy -= f.dot(x);
    out.grad -= f;
    if (load.term) {
        out.energy += load.term->energy(x, lambda);
        std::vector<Eigen::Triplet<double>> t;
        Eigen::VectorXd gt = Eigen::VectorXd::Zero(n_all);
        load.term->add_derivatives(x, lambda, gt, t);
        out.grad += gt;
        load_norm += gt.norm();
        if (want_tangent)
            for (const auto& tr : t) {
                const int i = order_.unknown_index[tr.row()], j = order_.unknown_index[tr.col()];
                if (i >= 0 && j >= 0 && i >= j) {
                    const int k = slot_of(pattern_, i, j);
                    if (k < 0)
                        throw Error(ErrorKind::Internal, "nonlinear skin: an energy term couples unknowns of no common element");
                    out.values[k] += tr.value();
                } else if (held_step && i >= 0 && j < 0) {
                    out.held_product[i] += tr.value() * (*held_step)[tr.col()];
                }
            }
    }
    out.scale = internal + load_norm;
}

double NonlinearSkinSolver::potential(const Eigen::VectorXd& x, const NonlinearLoad& load, double lambda,
                                      const Eigen::MatrixXd* follower) const {
    double energy = 0;
    Matrix12x3d xe;
    for (int e = 0; e < dofs_.elements(); ++e) {
        const Eigen::Matrix<int, 12, 1> d = dofs_.element_dofs(e);
        for (int i = 0; i < 12; ++i)
            for (int c = 0; c < 3; ++c) xe(i, c) = x[3 * d[i] + c];
        energy += shell_energy(elements_[e], xe, nullptr, nullptr);
    }
    for (std::size_t j = 0; j < model_.springs.size(); ++j) {
        const Spring& s = model_.springs[j];
        const int body = bodies_.spring_body.empty() ? 0 : bodies_.spring_body[j];
        const bool moving = body >= 0 && body < static_cast<int>(load.bodies.size());
        const Eigen::Vector3d X = rest_X_.row(s.node).transpose();
        const Eigen::Vector3d anchor = moving ? load.bodies[body].apply(s.anchor, lambda) : s.anchor;
        const Eigen::Vector3d rest = moving ? load.bodies[body].apply(X, lambda) : X;
        energy += spring_energy(x.segment<3>(3 * dofs_.value_dof(s.node)), anchor, rest, s.stiffness, s.shear,
                                nullptr, nullptr);
    }
    for (const auto& [va, vb] : model_.ties) {
        const int da = dofs_.value_dof(va), db = dofs_.value_dof(vb);
        if (da != db)
            energy += tie_energy(x.segment<3>(3 * da), x.segment<3>(3 * db),
                                 (rest_X_.row(va) - rest_X_.row(vb)).transpose(), model_.tie_stiffness, nullptr);
    }
    for (const Eigen::MatrixXd* F : {&load.force, follower}) {
        if (!F || F->size() == 0) continue;
        for (int v = 0; v < dofs_.nodes(); ++v)
            for (int c = 0; c < 3; ++c) energy -= lambda * (*F)(v, c) * x[3 * dofs_.value_dof(v) + c];
    }
    if (load.term) energy += load.term->energy(x, lambda);
    return energy;
}

double NonlinearSkinSolver::energy(const Eigen::VectorXd& x, const NonlinearLoad& load, double lambda) const {
    const Eigen::MatrixXd f = follower_forces(x, load);
    return potential(x, load, lambda, f.size() ? &f : nullptr);
}

Eigen::VectorXd NonlinearSkinSolver::gradient(const Eigen::VectorXd& x, const NonlinearLoad& load,
                                              double lambda) const {
    Assembly a;
    const Eigen::MatrixXd f = follower_forces(x, load);
    assemble(x, load, lambda, f.size() ? &f : nullptr, a, false, nullptr);
    return a.grad;
}

Eigen::SparseMatrix<double> NonlinearSkinSolver::tangent(const Eigen::VectorXd& x, const NonlinearLoad& load,
                                                         double lambda) const {
    Assembly a;
    assemble(x, load, lambda, nullptr, a, true, nullptr);
    Eigen::SparseMatrix<double> K = pattern_;
    std::copy(a.values.data(), a.values.data() + a.values.size(), K.valuePtr());
    return K;
}

bool NonlinearSkinSolver::factorize(Work& w, Eigen::SparseMatrix<double>& K, const Assembly& A,
                                    const Eigen::VectorXd& x, const NonlinearLoad& load, double lambda,
                                    const Eigen::MatrixXd* follower, NonlinearSolution& s) const {
    if (!w.factor) w.factor = make_sparse_factor(options_.linear);
    std::copy(A.values.data(), A.values.data() + A.values.size(), K.valuePtr());
    if (!w.analyzed) {
        w.factor->analyze(K);
        w.analyzed = true;
    }
    ++s.iterations;
    if (w.factor->refactorize(K, 0)) return true;
    Assembly C;
    assemble(x, load, lambda, follower, C, true, nullptr, true);
    std::copy(C.values.data(), C.values.data() + C.values.size(), K.valuePtr());
    ++s.shifted_factorizations;
    if (w.factor->refactorize(K, 0)) return true;
    double max_diag = 0;
    for (int j = 0; j < K.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
            if (it.row() == j) max_diag = std::max(max_diag, std::abs(it.value()));
    double mu = 1e-8 * std::max(max_diag, 1e-300);
    for (int k = 0; k < 16; ++k, mu *= 10)
        if (w.factor->refactorize(K, mu)) return true;
    return false;
}

namespace {

Eigen::VectorXd free_part(const Eigen::VectorXd& full, const UnknownOrder& o) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(o.free_unknowns.size()));
    for (Eigen::Index i = 0; i < r.size(); ++i) r[i] = full[o.free_unknowns[i]];
    return r;
}

void add_free(Eigen::VectorXd& full, const Eigen::VectorXd& free, const UnknownOrder& o, double scale = 1) {
    for (Eigen::Index i = 0; i < free.size(); ++i) full[o.free_unknowns[i]] += scale * free[i];
}

}  // namespace

int NonlinearSkinSolver::load_steps(const NonlinearLoad& load) const {
    double angle = 0;
    for (const RigidMotion& m : load.bodies) angle = std::max(angle, std::abs(m.angle_rad));
    const int by_rotation = options_.max_rotation_step_rad > 0
                                ? static_cast<int>(std::ceil(angle / options_.max_rotation_step_rad - 1e-9))
                                : 1;
    return std::max({1, options_.initial_load_steps, by_rotation});
}

NonlinearSolution NonlinearSkinSolver::solve_one(const NonlinearLoad& load, Work& w, int index) const {
    const auto t0 = Clock::now();
    NonlinearSolution s;
    const std::string what = "nonlinear skin solve, load " + std::to_string(index);
    Eigen::SparseMatrix<double> K = pattern_;
    Assembly A;
    // residuals relative to the largest force seen in this solve (||F|| +
    // ||grad E_int||): a rigid motion ends with no force at all
    double scale = 0;

    // Newton at load factor lambda from x (held DOFs already in place);
    // false if it does not converge.
    // Newton at load factor lambda from x (held DOFs already in place);
    // false if it does not converge. have_factor: w holds a factorised tangent
    // of a nearby state (the predictor's), usable for chord steps.
    bool have_factor = false;
    auto newton = [&](Eigen::VectorXd& x, double lambda, int& iterations) -> bool {
        iterations = 0;
        double last_rn = std::numeric_limits<double>::infinity();
        bool force_tangent = false;
        for (int it = 0; it <= options_.max_iterations; ++it) {
            const Eigen::MatrixXd fol = follower_forces(x, load);
            const Eigen::MatrixXd* fp = fol.size() ? &fol : nullptr;
            bool tangent = !options_.chord_steps || !have_factor || force_tangent;
            assemble(x, load, lambda, fp, A, tangent, nullptr);
            const Eigen::VectorXd r = free_part(A.grad, order_);
            const double rn = r.norm();
            scale = std::max(scale, A.scale);
            const double res = scale > 0 ? rn / scale : rn;
            s.residual_history.push_back(res);
            if (!std::isfinite(res) || !std::isfinite(A.energy)) return false;
            if (res <= options_.tolerance || rn == 0) return true;
            // The residual of positions has a round-off floor (the strains are
            // differences of metrics of size |X|^2): below 1e-7, a step that no
            // longer reduces it by 4 means it is there.
            if (it > 0 && res < kRoundOffResidual && res > 0.25 * s.residual_history[s.residual_history.size() - 2])
                return true;
            if (it == options_.max_iterations) return false;
            if (!tangent && rn > kChordContraction * last_rn) {
                // the chord steps stopped contracting: a fresh tangent
                assemble(x, load, lambda, fp, A, true, nullptr);
                tangent = true;
            }
            last_rn = rn;
            force_tangent = false;
            if (tangent) {
                if (!factorize(w, K, A, x, load, lambda, fp, s)) return false;
                have_factor = true;
            } else {
                ++s.chord_steps;
            }
            ++iterations;
            const Eigen::VectorXd dx = -w.factor->solve(r);
            if (!dx.allFinite()) return false;
            // a correction at the round-off of the positions themselves: done
            if (dx.lpNorm<Eigen::Infinity>() <= 1e-13 * position_scale_) {
                add_free(x, dx, order_);
                return true;
            }
            const double slope = r.dot(dx);
            double step = 1;
            bool accepted = false;
            Eigen::VectorXd trial;
            for (int ls = 0; ls < 20; ++ls, step *= 0.5) {
                trial = x;
                add_free(trial, dx, order_, step);
                const double e1 = potential(trial, load, lambda, fp);
                if (std::isfinite(e1) && e1 <= A.energy + 1e-4 * step * std::min(slope, 0.0)) {
                    accepted = true;
                    break;
                }
                // Near the solution the energy decrease is below its round-off:
                // take the full Newton step.
                if (ls == 0 && res < kRoundOffResidual && std::isfinite(e1)) {
                    accepted = true;
                    break;
                }
            }
            if (!accepted) {
                if (tangent) return false;
                force_tangent = true;  // a chord direction failed: retry with the tangent
                continue;
            }
            x = trial;
        }
        return false;
    };

    // first iterate: the given one, or the linear solution
    Eigen::VectorXd x;
    bool done = false;
    if (load.initial.size() != 0) {
        if (load.initial.size() != rest_.size())
            fail_input(what, "initial", "must have 3 x #dofs = " + std::to_string(rest_.size()) + " entries",
                       std::to_string(load.initial.size()));
        x = with_held(rest_ + load.initial, load, 1.0);
        int it = 0;
        if (newton(x, 1.0, it)) {
            s.step_lambda.push_back(1.0);
            s.step_iterations.push_back(it);
            done = true;
        } else {
            ++s.rejected_steps;
        }
    }
    if (!done) {
        // load steps from rest; each step starts from the linear solution about
        // the last converged state
        x = rest_;
        double lambda = 0;
        double dl = 1.0 / std::max(load.initial.size() != 0 ? 2 : 1, load_steps(load));
        int steps = 0;
        while (lambda < 1) {
            if (++steps > options_.max_load_steps)
                throw Error(ErrorKind::Numerical, what + ": Newton did not converge in " +
                                                      std::to_string(options_.max_load_steps) + " load steps (reached " +
                                                      std::to_string(lambda) + " of the load)");
            const double target = std::min(1.0, lambda + dl);
            Eigen::VectorXd y = x;
            bool ok = true;
            {
                // predictor: tangent at (x, lambda), right-hand side at target with
                // the held increment moved over
                const Eigen::VectorXd moved = with_held(x, load, target);
                const Eigen::VectorXd held_step = moved - x;
                const Eigen::MatrixXd fol = follower_forces(x, load);
                assemble(x, load, lambda, fol.size() ? &fol : nullptr, A, true, &held_step);
                Eigen::VectorXd rhs = A.held_product;
                Assembly B;
                assemble(x, load, target, fol.size() ? &fol : nullptr, B, false, nullptr);
                rhs += free_part(B.grad, order_);
                ok = factorize(w, K, A, x, load, lambda, fol.size() ? &fol : nullptr, s);
                have_factor = ok;
                if (ok) {
                    const Eigen::VectorXd dx = -w.factor->solve(rhs);
                    ok = dx.allFinite();
                    y = moved;
                    add_free(y, dx, order_);
                }
            }
            int it = 0;
            if (ok) ok = newton(y, target, it);
            if (ok) {
                x = y;
                lambda = target;
                s.step_lambda.push_back(lambda);
                s.step_iterations.push_back(it);
                if (it <= 4) dl *= 2;
            } else {
                ++s.rejected_steps;
                dl *= 0.5;
            }
        }
    }
    s.coefficients = x - rest_;
    s.displacement.resize(dofs_.nodes(), 3);
    for (int v = 0; v < dofs_.nodes(); ++v)
        s.displacement.row(v) = s.coefficients.segment<3>(3 * dofs_.value_dof(v)).transpose();
    s.residual = s.residual_history.empty() ? 0 : s.residual_history.back();
    s.energy = energy(x, load, 1.0);
    if (!s.coefficients.allFinite()) throw Error(ErrorKind::Numerical, what + ": non-finite solution");
    s.seconds = seconds_since(t0);
    return s;
}

std::vector<NonlinearSolution> NonlinearSkinSolver::linear_solve(const std::vector<NonlinearLoad>& loads) const {
    const auto t0 = Clock::now();
    std::vector<NonlinearSolution> out(loads.size());
    if (loads.empty()) return out;
    const Eigen::Index n_free = pattern_.rows();
    // one tangent at rest (no term: a term's Hessian depends on its load)
    NonlinearLoad rest_load;
    Assembly A;
    assemble(rest_, rest_load, 0.0, nullptr, A, true, nullptr);
    Eigen::SparseMatrix<double> K = pattern_;
    Eigen::MatrixXd B(n_free, static_cast<Eigen::Index>(loads.size()));
    std::vector<Eigen::VectorXd> moved(loads.size());
    // per load, on the solve's threads
    const int threads = std::max(1, std::min(options_.threads, static_cast<int>(loads.size())));
    parallel_for(static_cast<int>(loads.size()), threads, [&](int jj) {
        const std::size_t j = static_cast<std::size_t>(jj);
        const NonlinearLoad& load = loads[j];
        moved[j] = with_held(rest_, load, 1.0);
        const Eigen::VectorXd held_step = moved[j] - rest_;
        // K_free,held * held_step: a tangent assembly (ten gradients' time), so
        // only for a load that moves held DOFs or has a term of its own
        const bool tangent = load.term || held_step.lpNorm<Eigen::Infinity>() > 0;
        Assembly P;
        NonlinearLoad at_rest;
        at_rest.term = load.term;
        if (tangent) assemble(rest_, at_rest, 0.0, nullptr, P, true, &held_step);
        // the gradient at full load with the skin at rest
        const Eigen::MatrixXd fol = follower_forces(rest_, load);
        Assembly G;
        assemble(rest_, load, 1.0, fol.size() ? &fol : nullptr, G, false, nullptr);
        B.col(jj) = free_part(G.grad, order_);
        if (tangent) B.col(jj) += P.held_product;
        if (load.term) {
            // its own tangent
            Eigen::SparseMatrix<double> Kt = pattern_;
            Work own;
            if (!factorize(own, Kt, P, rest_, at_rest, 0.0, nullptr, out[j]))
                throw Error(ErrorKind::Numerical, "nonlinear skin: the tangent at rest is singular");
            const Eigen::VectorXd dx = -own.factor->solve(B.col(jj));
            B.col(jj).setZero();
            add_free(moved[j], dx, order_);
        }
    });
    Work w;
    if (!factorize(w, K, A, rest_, rest_load, 0.0, nullptr, out[0]))
        throw Error(ErrorKind::Numerical, "nonlinear skin: the tangent at rest is not positive definite");
    const Eigen::MatrixXd D = -w.factor->solve(B);
    for (std::size_t j = 0; j < loads.size(); ++j) {
        NonlinearSolution& s = out[j];
        Eigen::VectorXd x = moved[j];
        if (!loads[j].term) add_free(x, D.col(static_cast<Eigen::Index>(j)), order_);
        s.coefficients = x - rest_;
        s.displacement.resize(dofs_.nodes(), 3);
        for (int v = 0; v < dofs_.nodes(); ++v)
            s.displacement.row(v) = s.coefficients.segment<3>(3 * dofs_.value_dof(v)).transpose();
        s.step_lambda.push_back(1.0);
        s.step_iterations.push_back(0);
        s.seconds = seconds_since(t0);
    }
    return out;
}

std::vector<NonlinearSolution> NonlinearSkinSolver::solve(const std::vector<NonlinearLoad>& loads) const {
    std::vector<NonlinearLoad> started = loads;
    std::vector<std::size_t> need;
    for (std::size_t j = 0; j < loads.size(); ++j)
        if (loads[j].initial.size() == 0 && load_steps(loads[j]) == 1) need.push_back(j);
    if (!need.empty()) {
        std::vector<NonlinearLoad> sub;
        for (std::size_t j : need) sub.push_back(loads[j]);
        const std::vector<NonlinearSolution> lin = linear_solve(sub);
        for (std::size_t k = 0; k < need.size(); ++k) started[need[k]].initial = lin[k].coefficients;
    }
    std::vector<NonlinearSolution> out(loads.size());
    const int threads = std::max(1, std::min(options_.threads, static_cast<int>(loads.size())));
    std::vector<Work> work(static_cast<std::size_t>(threads));
    std::vector<std::exception_ptr> errors(loads.size());
    // parallel_for gives thread t the indices j with j % threads == t: one Work each
    parallel_for(static_cast<int>(loads.size()), threads, [&](int j) {
        try {
            out[j] = solve_one(started[j], work[static_cast<std::size_t>(j % threads)], j);
        } catch (...) {
            errors[j] = std::current_exception();
        }
    });
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    return out;
}

NonlinearSolution NonlinearSkinSolver::solve(const NonlinearLoad& load) const {
    return solve(std::vector<NonlinearLoad>{load}).front();
}

}  // namespace mimik::fem
