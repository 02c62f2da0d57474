#include "muscles/emotion_set.hpp"

#include "core/error.hpp"
#include "core/json_file.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace mimik {

const Emotion* EmotionSet::find(const std::string& name) const {
    for (const Emotion& e : emotions)
        if (e.name == name) return &e;
    return nullptr;
}

std::vector<EmotionTerm> parse_facs_recipe(const std::string& recipe, const FacsTable& facs,
                                           const std::string& file, const std::string& field) {
    std::vector<EmotionTerm> out;
    std::set<int> seen;
    size_t i = 0;
    while (i <= recipe.size()) {
        const size_t j = recipe.find('+', i);
        std::string term = recipe.substr(i, j == std::string::npos ? std::string::npos : j - i);
        while (!term.empty() && std::isspace((unsigned char)term.back())) term.pop_back();
        while (!term.empty() && std::isspace((unsigned char)term.front())) term.erase(term.begin());
        size_t k = 0;
        while (k < term.size() && std::isdigit((unsigned char)term[k])) ++k;
        if (k == 0 || k > 2 || term.size() > k + 1)
            fail_input(file, field, "malformed action unit term (expected e.g. 12 or 5B)", term);
        EmotionTerm t;
        t.au = std::stoi(term.substr(0, k));
        t.letter = term.size() == k + 1 ? term[k] : 'E';
        if (!facs.find(t.au)) fail_input(file, field, "action unit not in " + facs.path, term);
        if (facs.find(t.au)->sideways())
            fail_input(file, field,
                       "moves the jaw to one side, so it needs a side (L or R, as a blendshape's L30 / R30), "
                       "which a recipe of both sides does not have",
                       term);
        if (!facs.intensities.count(t.letter))
            fail_input(file, field, "unknown FACS intensity letter (A..E)", term);
        t.intensity = facs.intensity(t.letter, field);
        if (!seen.insert(t.au).second) fail_input(file, field, "action unit listed twice", term);
        out.push_back(t);
        if (j == std::string::npos) break;
        i = j + 1;
    }
    return out;
}

EmotionSet load_emotions(const std::string& path, const FacsTable& facs) {
    const JsonFile file = JsonFile::load(path);
    const JsonFile::Node root = file.node();
    if (root["format"].string() != "mimik-emotions") root["format"].fail("must be \"mimik-emotions\"");
    if (root["version"].integer() != 1) root["version"].fail("unsupported version (this baker reads 1)");
    EmotionSet s;
    s.path = path;
    const JsonFile::Node list = root["emotions"];
    if (!list.is_array() || list.size() == 0) list.fail("must be a non-empty array");
    for (size_t i = 0; i < list.size(); ++i) {
        const JsonFile::Node n = list[i];
        Emotion e;
        e.name = n["name"].string();
        if (e.name.empty()) n["name"].fail("must not be empty");
        if (s.find(e.name)) n["name"].fail("duplicate emotion");
        e.where = path + ": " + n.path();
        e.jaw = n.has("jaw") ? n["jaw"].boolean() : false;
        if (n.has("muscles")) {
            const JsonFile::Node ms = n["muscles"];
            if (!ms.is_object()) ms.fail("must be an object of muscle name -> activation");
            for (auto it = ms.json().begin(); it != ms.json().end(); ++it)
                e.muscles.emplace_back(it.key(), ms[it.key()].number(-2.0, 4.0));
            e.explicit_muscles = true;
            e.jaw_deg = n.has("jaw_deg") ? n["jaw_deg"].number(-10.0, 45.0) : 0.0;
            if (n.has("recipe")) e.recipe = n["recipe"].string();
        } else {
            e.recipe = n["recipe"].string();
            e.terms = parse_facs_recipe(e.recipe, facs, path, n["recipe"].path());
        }
        s.emotions.push_back(e);
    }
    return s;
}

EmotionSet default_emotions(const FacsTable& facs) { return load_emotions(data_path("emotions.json"), facs); }

Activation terms_activation(const std::vector<EmotionTerm>& terms, const FacsTable& facs,
                            const std::vector<std::string>& muscle_names, bool with_jaw) {
    Activation a;
    a.muscles = Eigen::VectorXd::Zero(Eigen::Index(muscle_names.size()));
    for (const EmotionTerm& t : terms) {
        const ActionUnit* au = facs.find(t.au);
        if (!au) continue;
        for (const auto& mw : au->muscles)
            for (size_t m = 0; m < muscle_names.size(); ++m)
                if (muscle_names[m] == mw.first) a.muscles(Eigen::Index(m)) += t.intensity * mw.second;
        if (with_jaw) {
            a.jaw_deg += t.intensity * au->jaw_deg;
            a.jaw_forward_mm += t.intensity * au->jaw_forward_mm;
            a.lips_closed_jaw_deg += t.intensity * au->lips_closed_jaw_deg;
        }
        a.lid_l += t.intensity * au->lids;
        a.lid_r += t.intensity * au->lids;
        a.puff_mm += t.intensity * au->puff_mm;
        a.tongue_out_mm += t.intensity * au->tongue_out_mm;
        for (size_t k = 0; k < 4; ++k) {
            a.gaze_l[k] += t.intensity * au->gaze_mm[k];
            a.gaze_r[k] += t.intensity * au->gaze_mm[k];
            a.lip_roll[k] += t.intensity * au->lip_roll_mm[k];
        }
    }
    return a;
}

Activation emotion_activation(const Emotion& emotion, const FacsTable& facs,
                              const std::vector<std::string>& muscle_names) {
    if (!emotion.explicit_muscles) return terms_activation(emotion.terms, facs, muscle_names, emotion.jaw);
    Activation a;
    a.muscles = Eigen::VectorXd::Zero(Eigen::Index(muscle_names.size()));
    // Besides the muscles, the bake's other unit fields as mimik-editor shows
    // them (a stored MUSCLE field each, activation 1 = the field as baked): the
    // eyelids' closing, the gaze's lid motion and the lips' roll (1 mm) and the
    // jaw's other movements, the puff and the tongue's show at their references.
    const FacsTable::JawMoveReferences ref = facs.jaw_move_references();
    for (const auto& mw : emotion.muscles) {
        if (mw.first == "lid_l" || mw.first == "lid_r") {
            (mw.first == "lid_l" ? a.lid_l : a.lid_r) += mw.second;
            continue;
        }
        bool margin = false;
        for (int k = 0; k < 4 && !margin; ++k)
            for (char eye : {'l', 'r'})
                if (mw.first == gaze_field_name(eye, k)) {
                    (eye == 'l' ? a.gaze_l : a.gaze_r)[size_t(k)] += mw.second;
                    margin = true;
                }
        for (int k = 0; k < 4 && !margin; ++k)
            if (mw.first == lip_roll_field_name(k)) {
                a.lip_roll[size_t(k)] += mw.second;
                margin = true;
            }
        if (margin) continue;  // a lid or lip margin's unit field
        if (mw.first == "puff") {
            a.puff_mm += mw.second * ref.puff_mm;
            continue;
        }
        if (mw.first == "tongue") {
            a.tongue_out_mm += mw.second * ref.tongue_out_mm;
            continue;
        }
        if (mw.first == "jaw_forward" || mw.first == "jaw_left" || mw.first == "jaw_right" ||
            mw.first == "lips_closed") {
            if (mw.first == "jaw_forward") a.jaw_forward_mm += mw.second * ref.forward_mm;
            if (mw.first == "jaw_left") a.jaw_lateral_mm += mw.second * ref.lateral_mm;
            if (mw.first == "jaw_right") a.jaw_lateral_mm -= mw.second * ref.lateral_mm;
            if (mw.first == "lips_closed") a.lips_closed_jaw_deg += mw.second * ref.lips_closed_jaw_deg;
            continue;
        }
        auto it = std::find(muscle_names.begin(), muscle_names.end(), mw.first);
        if (it == muscle_names.end())
            fail_input(emotion.where, "muscles." + mw.first, "no muscle of this name in the bake", mw.first);
        a.muscles(Eigen::Index(it - muscle_names.begin())) += mw.second;
    }
    a.jaw_deg = emotion.jaw || emotion.jaw_deg != 0 ? emotion.jaw_deg : 0.0;
    return a;
}

}  // namespace mimik
