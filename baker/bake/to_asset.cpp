#include "bake/to_asset.hpp"

#include "bake/render_lod.hpp"
#include "bake/inner_surfaces.hpp"
#include "core/error.hpp"
#include "surface/mesh_geometry.hpp"
#include "fem/refine.hpp"
#include "fem/skin_surface.hpp"

#include <Eigen/Geometry>

namespace mimik {

namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Area-weighted unit vertex normals of the output mesh: the sum over a
// node's triangles of (b - a) x (c - a), normalised, exactly what the runtime
// computes (mimik_compute_normals, MIMIK_NORMALS_RECOMPUTE), so that stored
// rest normals and blended normal deltas agree with recomputed normals.
// Nodes on no (or only degenerate) triangles keep fallback's normal.
// V #V by 3, F #F by 3, fallback #V by 3.
Eigen::MatrixXd mesh_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& fallback) {
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
        const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
        const Eigen::Vector3d n = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) N.row(F(t, k)) += n.transpose();
    }
    for (Eigen::Index i = 0; i < N.rows(); ++i) {
        const double l = N.row(i).norm();
        N.row(i) = l > 0 ? Eigen::RowVector3d(N.row(i) / l) : Eigen::RowVector3d(fallback.row(i));
    }
    return N;
}

nlohmann::json activations(const ExpressionBake& b, const FieldRecipe& r) {
    nlohmann::json a = nlohmann::json::object();
    for (size_t m = 0; m < b.muscle_names.size(); ++m)
        if (r.muscles.size() > Eigen::Index(m) && r.muscles(Eigen::Index(m)) != 0)
            a[b.muscle_names[m]] = r.muscles(Eigen::Index(m));
    return a;
}

// One muscle as placed on the head (every value the editor and a re-bake need).
nlohmann::json muscle_metadata(const PlacedMuscle& m) {
    nlohmann::json j;
    j["name"] = m.name;
    j["side"] = std::string(1, m.side);
    j["width_mm"] = m.width_mm;
    j["force_n"] = m.force_n;
    j["force_group"] = m.force_group;
    j["overridden"] = m.overridden;
    switch (m.type) {
        case MuscleType::Linear:
            j["type"] = "linear";
            j["origin"] = vec(m.origin);
            j["insertion"] = vec(m.insertion);
            j["origin_normal"] = vec(m.origin_normal);
            j["insertion_normal"] = vec(m.insertion_normal);
            j["kappa"] = m.kappa;
            break;
        case MuscleType::Sphincter:
            j["type"] = "sphincter";
            j["centre"] = vec(m.centre);
            j["axis_u"] = vec(m.axis_u);
            j["axis_v"] = vec(m.axis_v);
            j["normal"] = vec(m.normal);
            j["semi_axes_mm"] = {m.semi_axes_mm.x(), m.semi_axes_mm.y()};
            j["centre_pull"] = m.centre_pull;
            break;
    }
    return j;
}

// The jaw's movements besides the opening in a recipe, where it has them.
void add_jaw_moves(nlohmann::json& j, const FieldRecipe& r) {
    if (r.jaw_forward_mm != 0) j["jaw_forward_mm"] = r.jaw_forward_mm;
    if (r.jaw_lateral_mm != 0) j["jaw_lateral_mm"] = r.jaw_lateral_mm;
    if (r.lips_closed_jaw_deg != 0) j["lips_closed_jaw_deg"] = r.lips_closed_jaw_deg;
    if (r.tongue_out_mm != 0) j["tongue_out_mm"] = r.tongue_out_mm;  // not the jaw's, but moved with it
}

}  // namespace

Eigen::MatrixXd mandible_motion(const ExpressionBake& b, const FieldRecipe& recipe, const Eigen::MatrixXd& P) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(P.rows(), 3);
    if (!b.has_jaw) return d;
    auto add = [&](const MandibleMove& move, double share) {
        for (Eigen::Index i = 0; i < P.rows(); ++i) {
            const Eigen::Vector3d p = P.row(i).transpose();
            d.row(i) += share * (move.apply(p) - p).transpose();
        }
    };
    if (recipe.jaw_deg != 0)
        add(jaw_opening(b.jaw_axis, b.jaw_axis.reference_deg), recipe.jaw_deg / b.jaw_axis.reference_deg);
    for (const auto& [f, share] : b.jaw_move_terms(recipe)) {
        if (f == &b.jaw_forward) add(jaw_protrusion(b.jaw_axis, f->reference), share);
        if (f == &b.jaw_left) add(jaw_laterotrusion(b.jaw_axis, f->reference), share);
        if (f == &b.jaw_right) add(jaw_laterotrusion(b.jaw_axis, -f->reference), share);
        // lips_closed: the skin's difference at the same jaw opening, no motion of the bone
    }
    return d;
}

nlohmann::json bake_metadata(const HeadModel& head, const ExpressionBake& b, const AssetOptions& options) {
    using nlohmann::json;
    json doc;
    doc["format"] = "mimik-bake-metadata";
    doc["version"] = 1;
    doc["source"] = head.source;
    doc["units"] = {{"length", "mm"}, {"force", "N"}, {"traction", "kPa"}, {"angle", "degrees"}};
    doc["frame"] = "head frame: +y up, face toward +z, +x the subject's left";
    doc["combination"] =
        "field = sum over muscles of activation * MUSCLE field (mm per unit activation) + "
        "jaw_deg / jaw.reference_deg * MUSCLE field \"jaw\" + lid_l * MUSCLE field \"lid_l\" + lid_r * MUSCLE "
        "field \"lid_r\" (eyelid closure 0..1, eyes that are open only) + the jaw's other movements, each amount / its "
        "jaw.moves reference * its MUSCLE field (jaw_forward_mm: \"jaw_forward\"; jaw_lateral_mm > 0: \"jaw_left\", "
        "< 0: \"jaw_right\"; lips_closed_jaw_deg: \"lips_closed\") + gaze_l[k] * MUSCLE field \"gaze_l_<k>\" + "
        "gaze_r[k] * MUSCLE field \"gaze_r_<k>\" (the lid margins following the gaze, mm; k = upper_x, upper_y, "
        "lower_x, lower_y) + lip_roll[k] * MUSCLE field \"lip_roll_<k>\" (the lip margins rolling in, mm at the lip's "
        "middle; k = upper_y, upper_z, lower_y, lower_z) + puff_mm / puff.reference * MUSCLE field \"puff\" (air in "
        "the closed mouth) + tongue_out_mm / tongue.reference_mm * MUSCLE field \"tongue\" (the tongue shown: its "
        "vertices only); AU, EMOTION and BLENDSHAPE fields are such sums";
    doc["refine_splits"] = options.refine_splits;
    json muscles = json::array();
    for (const PlacedMuscle& m : b.muscles) muscles.push_back(muscle_metadata(m));
    doc["muscles"] = muscles;
    if (b.has_jaw) {
        doc["jaw"] = {{"condyle_l", vec(b.jaw_axis.condyle_l)}, {"condyle_r", vec(b.jaw_axis.condyle_r)},
                      {"reference_deg", b.jaw_axis.reference_deg}, {"max_deg", b.jaw_axis.max_deg},
                      {"field", "jaw"}};
        json moves = json::array();
        for (const JawMoveField* f : {&b.jaw_forward, &b.jaw_left, &b.jaw_right, &b.lips_closed})
            if (f->baked())
                moves.push_back({{"field", f->name},
                                 {"reference", f->reference},
                                 {"unit", f == &b.lips_closed ? "degrees of jaw opening" : "mm at the incisal point"}});
        doc["jaw"]["moves"] = moves;
    }
    json lids = json::array();
    for (size_t e = 0; e < b.lid_names.size(); ++e) {
        const LidOpening& eye = head.eyes[e];
        lids.push_back({{"field", b.lid_names[e]}, {"opening", eye.name}, {"eyeball_centre", vec(eye.eyeball_centre)},
                        {"eyeball_radius_mm", eye.eyeball_radius_mm}, {"upper_margin_nodes", eye.upper.size()},
                        {"lower_margin_nodes", eye.lower.size()}});
    }
    doc["eyelids"] = lids;
    if (b.puff.baked())
        doc["puff"] = {{"field", b.puff.name}, {"reference_mm", b.puff.reference},
                       {"what", "air in the closed mouth (AU 34), solved at the reference's largest motion"}};
    if (b.tongue_reference > 0 && options.inner_surfaces)
        doc["tongue"] = {{"field", "tongue"}, {"reference_mm", b.tongue_reference}, {"lift_mm", b.tongue_lift_mm},
                         {"what", "the tongue shown (AU 19): its tip past the lips' contact line by reference_mm; "
                                  "inner surfaces only, no skin moves"}};
    json intens = json::object();
    for (const auto& kv : b.facs.intensities) intens[std::string(1, kv.first)] = kv.second;
    doc["intensities"] = intens;
    json aus = json::array();
    for (size_t i = 0; i < b.facs.action_units.size(); ++i) {
        const ActionUnit& au = b.facs.action_units[i];
        json m = json::object();
        for (const auto& mw : au.muscles) m[mw.first] = mw.second;
        aus.push_back({{"name", au.id()}, {"number", au.number}, {"label", au.name}, {"muscles", m},
                       {"jaw_deg", au.jaw_deg}, {"lids", au.lids}, {"jaw_forward_mm", au.jaw_forward_mm},
                       {"jaw_lateral_mm", au.jaw_lateral_mm}, {"lips_closed_jaw_deg", au.lips_closed_jaw_deg},
                       {"gaze_mm", au.gaze_mm}, {"lip_roll_mm", au.lip_roll_mm}, {"puff_mm", au.puff_mm},
                       {"tongue_out_mm", au.tongue_out_mm}});
        // The baked field's activations: the fibres' at the field's lengths.
        for (size_t k = 0; k < b.au_names.size(); ++k)
            if (b.au_names[k] == au.id()) aus.back()["activations"] = activations(b, b.au_recipes[k]);
    }
    doc["action_units"] = aus;
    json emotions = json::array();
    for (size_t i = 0; i < b.emotions.emotions.size(); ++i) {
        const Emotion& e = b.emotions.emotions[i];
        json terms = json::array();
        for (const EmotionTerm& t : e.terms)
            terms.push_back({{"au", t.au}, {"letter", std::string(1, t.letter)}, {"intensity", t.intensity}});
        emotions.push_back({{"name", e.name}, {"recipe", e.recipe}, {"jaw", e.jaw}, {"action_units", terms},
                            {"activations", activations(b, b.emotion_recipes[i])},
                            {"jaw_deg", b.emotion_recipes[i].jaw_deg}, {"lid_l", b.emotion_recipes[i].lid_l},
                            {"lid_r", b.emotion_recipes[i].lid_r}, {"gaze_l", b.emotion_recipes[i].gaze_l},
                            {"gaze_r", b.emotion_recipes[i].gaze_r}, {"lip_roll", b.emotion_recipes[i].lip_roll},
                            {"puff_mm", b.emotion_recipes[i].puff_mm}});
        add_jaw_moves(emotions.back(), b.emotion_recipes[i]);
    }
    doc["emotions"] = emotions;
    json shapes = json::array();
    for (const BlendshapeRecipe& r : options.blendshapes.shapes) {
        shapes.push_back({{"name", r.name}, {"facs", r.codes}, {"activations", activations(b, r.recipe)},
                          {"jaw_deg", r.recipe.jaw_deg}, {"lid_l", r.recipe.lid_l}, {"lid_r", r.recipe.lid_r},
                          {"gaze_l", r.recipe.gaze_l}, {"gaze_r", r.recipe.gaze_r}, {"lip_roll", r.recipe.lip_roll},
                          {"puff_mm", r.recipe.puff_mm}});
        add_jaw_moves(shapes.back(), r.recipe);
    }
    doc["blendshapes"] = shapes;
    doc["skipped_blendshapes"] = options.blendshapes.skipped;
    // No timings: the file depends only on the inputs, the options and the
    // baker (they go to the log and to `mimik-bake bake --report`).
    doc["solve"] = {{"backend", b.stats.backend},   {"nodes", b.stats.nodes},
                    {"unknowns", b.stats.unknowns}, {"factor_nonzeros", b.stats.factor_nonzeros},
                    {"residuals", b.residuals},     {"skin", b.skin}};
    if (!options.motion_report.is_null()) doc["motion"] = options.motion_report;
    if (!b.residual_histories.empty()) {
        // the Newton residual history of every field (nonlinear skin)
        json histories = json::object();
        for (size_t i = 0; i < b.residual_histories.size(); ++i)
            histories[i < b.muscle_names.size() ? b.muscle_names[i] : std::string("jaw")] = b.residual_histories[i];
        doc["solve"]["residual_histories"] = histories;
    }
    if (!b.lips_pressed.empty()) {
        // unit fields solved with the lips tied (bake/lip_contact.hpp)
        doc["solve"]["lips_pressed"] = b.lips_pressed;
    }
    return doc;
}

MimikAsset to_asset(const HeadModel& head, const ExpressionBake& b, const AssetOptions& options) {
    const std::string src = head.source.empty() ? std::string("head model") : head.source;
    for (const Eigen::MatrixXd& f : b.muscle_fields)
        if (f.rows() != head.V.rows()) fail_input(src, "V", "the bake belongs to another head (node counts differ)");
    if (options.refine_splits < 0 || options.refine_splits > 4)
        fail_input(src, "refine_splits", "must be 0..4", std::to_string(options.refine_splits));

    const fem::SkinModel model = fem::skin_model(head);
    const fem::SkinSurface surface(model);
    fem::Refinement r = fem::refine(model, options.refine_splits);
    if (options.refine_splits == 0) {
        // Keep the FEM's node order, so the asset's nodes are the head's nodes.
        bool complete = true;
        for (int c : r.corner) complete = complete && c >= 0;
        if (complete) {
            fem::Refinement same = r;
            std::vector<int> to_node(r.corner.size());
            for (size_t v = 0; v < r.corner.size(); ++v) {
                same.element[v] = r.element[size_t(r.corner[v])];
                same.bary.row(Eigen::Index(v)) = r.bary.row(r.corner[v]);
                to_node[size_t(r.corner[v])] = int(v);
                same.corner[v] = int(v);
            }
            for (Eigen::Index f = 0; f < r.F.rows(); ++f)
                for (int k = 0; k < 3; ++k) same.F(f, k) = to_node[size_t(r.F(f, k))];
            r = same;
        }
    }
    const Eigen::MatrixXd rest = fem::evaluate_positions(surface, r);
    const Eigen::MatrixXd rest_n = mesh_normals(rest, r.F, fem::evaluate_normals(surface, r));

    // The mouth's pocket and the eyeballs, after the skin's vertices (inner_surfaces.hpp).
    TongueShow show;
    show.out_mm = b.tongue_reference;
    show.lift_mm = b.tongue_lift_mm;
    const InnerSurfaces inner = options.inner_surfaces ? inner_surfaces(head, show) : InnerSurfaces{};
    const Eigen::Index ns = rest.rows(), ni = inner.V.rows();
    // Skin values at the head's nodes (the asset vertex of each node) -> inner vertices.
    auto inner_values = [&](const Eigen::MatrixXd& skin) {
        Eigen::MatrixXd at_nodes(head.V.rows(), 3);
        for (Eigen::Index v = 0; v < head.V.rows(); ++v) at_nodes.row(v) = skin.row(r.corner[size_t(v)]);
        return Eigen::MatrixXd(inner.follow * at_nodes);
    };
    const Eigen::MatrixXd inner_n =
        ni ? mesh_normals(inner.V, inner.F, Eigen::MatrixXd::Zero(ni, 3)) : Eigen::MatrixXd(0, 3);

    MimikAsset a;
    a.V.resize(ns + ni, 3);
    a.V << rest.cast<float>(), inner.V.cast<float>();
    a.F.resize(r.F.rows() + inner.F.rows(), 3);
    a.F.topRows(r.F.rows()) = r.F.cast<uint32_t>();
    if (ni) a.F.bottomRows(inner.F.rows()) = (inner.F.array() + int(ns)).cast<uint32_t>();
    a.N.resize(ns + ni, 3);
    a.N << rest_n.cast<float>(), inner_n.cast<float>();
    const Eigen::MatrixXd& skin_tc = ni ? inner.skin_TC : head.TC;
    if (skin_tc.rows() == head.V.rows()) {
        a.TC.resize(ns + ni, 2);
        for (Eigen::Index i = 0; i < ns; ++i) {
            const int e = r.element[size_t(i)];
            Eigen::Vector2d t = Eigen::Vector2d::Zero();
            for (int k = 0; k < 3; ++k) t += r.bary(i, k) * skin_tc.row(head.F(e, k)).transpose();
            a.TC.row(i) = t.cast<float>().transpose();
        }
        if (ni) a.TC.bottomRows(ni) = inner.TC.cast<float>();
    }
    if (ni) a.texture = inner.texture;
    else if (!head.texture.empty() && head.texture.channels == 3) a.texture = head.texture;
    // The decimated copies cover everything drawn: the skin and, after it, the
    // mouth's pocket and the eyeballs (each part gets its share of the target).
    if (!options.render_lod_triangles.empty()) {
        Eigen::MatrixXd all(ns + ni, 3);
        all << rest, inner.V;
        const Eigen::MatrixXi all_f = a.F.cast<int>();
        for (const int target : options.render_lod_triangles)
            if (target > 0 && target < all_f.rows()) a.render_lods.push_back(decimate_for_rendering(all, all_f, target));
    }

    // the inner vertices that move with the mandible, and their rest positions
    std::vector<Eigen::Index> jaw_rows;
    for (size_t i = 0; i < inner.on_mandible.size(); ++i)
        if (inner.on_mandible[i]) jaw_rows.push_back(Eigen::Index(i));
    Eigen::MatrixXd jaw_rest(Eigen::Index(jaw_rows.size()), 3);
    for (size_t i = 0; i < jaw_rows.size(); ++i) jaw_rest.row(Eigen::Index(i)) = inner.V.row(jaw_rows[i]);
    auto add = [&](mimik_field_kind kind, const std::string& name, const Eigen::VectorXd& coefficients,
                   const FieldRecipe* recipe = nullptr) {
        AssetField f;
        f.kind = kind;
        f.name = name;
        const Eigen::MatrixXd moved = fem::evaluate_positions(surface, r, &coefficients);
        const Eigen::MatrixXd skin = moved - rest;
        Eigen::MatrixXd in = inner_values(skin);
        if (recipe && !jaw_rows.empty()) {
            const Eigen::MatrixXd m = mandible_motion(b, *recipe, jaw_rest);
            for (size_t i = 0; i < jaw_rows.size(); ++i) in.row(jaw_rows[i]) += m.row(Eigen::Index(i));
        }
        if (recipe && recipe->tongue_out_mm != 0 && inner.tongue_out.rows() == ni)
            in += (recipe->tongue_out_mm / b.tongue_reference) * inner.tongue_out;
        f.values.resize(ns + ni, 3);
        f.values << skin.cast<float>(), in.cast<float>();
        // The change of the recomputed normal at weight 1: blending it is exact
        // at a single field and the rest (see docs/runtime.md for mixes).
        if (options.normal_deltas) {
            const Eigen::MatrixXd dn = mesh_normals(moved, r.F, rest_n) - rest_n;
            const Eigen::MatrixXd inner_dn =
                ni ? Eigen::MatrixXd(mesh_normals(inner.V + in, inner.F, inner_n) - inner_n) : Eigen::MatrixXd(0, 3);
            f.normal_deltas.resize(ns + ni, 3);
            f.normal_deltas << dn.cast<float>(), inner_dn.cast<float>();
        }
        a.fields.push_back(std::move(f));
    };
    for (size_t i = 0; i < b.emotion_names.size(); ++i)
        add(MIMIK_FIELD_EMOTION, b.emotion_names[i], b.coefficients(b.emotion_recipes[i]), &b.emotion_recipes[i]);
    if (options.keep_muscle_fields) {
        for (size_t m = 0; m < b.muscle_names.size(); ++m)
            add(MIMIK_FIELD_MUSCLE, b.muscle_names[m], b.muscle_coefficients[m]);
        FieldRecipe jaw_unit;
        jaw_unit.jaw_deg = b.jaw_axis.reference_deg;
        if (b.has_jaw) add(MIMIK_FIELD_MUSCLE, "jaw", b.jaw_coefficients, &jaw_unit);
        for (const JawMoveField* f : {&b.jaw_forward, &b.jaw_left, &b.jaw_right, &b.lips_closed}) {
            if (!b.has_jaw || !f->baked()) continue;
            FieldRecipe unit;  // the field as baked: its movement at its reference
            if (f == &b.jaw_forward) unit.jaw_forward_mm = f->reference;
            if (f == &b.jaw_left) unit.jaw_lateral_mm = f->reference;
            if (f == &b.jaw_right) unit.jaw_lateral_mm = -f->reference;
            add(MIMIK_FIELD_MUSCLE, f->name, f->coefficients, &unit);  // lips_closed: the mandible as in the jaw field, no motion of its own
        }
        for (size_t e = 0; e < b.lid_names.size(); ++e) add(MIMIK_FIELD_MUSCLE, b.lid_names[e], b.lid_coefficients[e]);
        for (size_t k = 0; k < b.gaze_names.size(); ++k) add(MIMIK_FIELD_MUSCLE, b.gaze_names[k], b.gaze_coefficients[k]);
        for (size_t k = 0; k < b.lip_roll_names.size(); ++k)
            add(MIMIK_FIELD_MUSCLE, b.lip_roll_names[k], b.lip_roll_coefficients[k]);
        if (b.puff.baked()) add(MIMIK_FIELD_MUSCLE, b.puff.name, b.puff.coefficients);
        if (inner.tongue_out.rows() == ni && ni > 0) {
            FieldRecipe unit;  // the tongue shown at its reference; no skin moves
            unit.tongue_out_mm = b.tongue_reference;
            add(MIMIK_FIELD_MUSCLE, "tongue", b.coefficients(FieldRecipe{}), &unit);
        }
    }
    if (options.keep_au_fields)
        for (size_t i = 0; i < b.au_names.size(); ++i)
            add(MIMIK_FIELD_ACTION_UNIT, b.au_names[i], b.coefficients(b.au_recipes[i]), &b.au_recipes[i]);
    for (const BlendshapeRecipe& r : options.blendshapes.shapes)
        add(MIMIK_FIELD_BLENDSHAPE, r.name, b.coefficients(r.recipe), &r.recipe);
    if (options.keep_force_fields) {
        for (size_t m = 0; m < b.muscle_names.size(); ++m) {
            AssetField f;
            f.kind = MIMIK_FIELD_MUSCLE_FORCE;
            f.name = b.muscle_names[m];
            f.values = Eigen::MatrixXf::Zero(ns + ni, 3);
            for (Eigen::Index v = 0; v < head.V.rows(); ++v)
                f.values.row(r.corner[size_t(v)]) = b.muscle_forces[m].row(v).cast<float>();
            f.max_error = 1e-5f;  // forces are millinewtons per node
            a.fields.push_back(std::move(f));
        }
    }
    nlohmann::json meta = bake_metadata(head, b, options);
    meta["inner_surfaces"] = {{"first_vertex", ns}, {"pocket_vertices", inner.pocket_vertices},
                              {"teeth_vertices", inner.teeth_vertices},
                              {"tongue_vertices", inner.tongue_vertices}, {"eyeball_vertices", inner.eyeball_vertices},
                              {"crown_vertices", inner.crown_vertices},
                              {"note", "vertices after the skin's: the mouth's pocket (moves with the lips), the teeth "
                                       "(the upper still, the lower with the mandible), the tongue (with the "
                                       "mandible), the eyeballs (rigid) and the cap over the crown's border "
                                       "(with its rim); not part of the FEM"}};
    a.metadata_json = meta.dump();
    return a;
}

}  // namespace mimik
