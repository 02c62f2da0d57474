#include "muscles/facs_table.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/json_file.hpp"

#include <set>

namespace mimik {

const ActionUnit* FacsTable::find(int number) const {
    for (const ActionUnit& a : action_units)
        if (a.number == number) return &a;
    return nullptr;
}

double FacsTable::intensity(char letter, const std::string& where) const {
    auto it = intensities.find(letter);
    if (it == intensities.end())
        fail_input(path, where, "unknown FACS intensity letter (A..E)", std::string(1, letter));
    return it->second;
}

namespace {

// A motion of an opening's two margins: {"upper_mm": [a, b], "lower_mm": [c, d]}
// -> (a, b, c, d), each within +-limit mm.
void read_margins(const JsonFile::Node& g, const std::string& pair, double limit, std::array<double, 4>& out) {
    if (!g.is_object()) g.fail("must be an object with upper_mm and lower_mm, each " + pair);
    const char* keys[2] = {"upper_mm", "lower_mm"};
    for (int m = 0; m < 2; ++m) {
        const JsonFile::Node v = g[keys[m]];
        if (!v.is_array() || v.size() != 2) v.fail("must be " + pair);
        for (size_t k = 0; k < 2; ++k) out[size_t(2 * m) + k] = v[k].number(-limit, limit);
    }
}

}  // namespace

FacsTable load_facs(const std::string& path, const MuscleTemplate& muscles) {
    const JsonFile file = JsonFile::load(path);
    const JsonFile::Node root = file.node();
    if (root["format"].string() != "mimik-facs") root["format"].fail("must be \"mimik-facs\"");
    if (root["version"].integer() != 1) root["version"].fail("unsupported version (this baker reads 1)");
    FacsTable t;
    t.path = path;
    const JsonFile::Node in = root["intensities"];
    double previous = 0;
    for (char c : std::string("ABCDE")) {
        const double v = in[std::string(1, c)].number(0.0, 1.0);
        if (v <= previous) in[std::string(1, c)].fail("must grow from A to E");
        previous = v;
        t.intensities[c] = v;
    }
    const JsonFile::Node list = root["action_units"];
    if (!list.is_array() || list.size() == 0) list.fail("must be a non-empty array");
    std::set<int> seen;
    for (size_t i = 0; i < list.size(); ++i) {
        const JsonFile::Node n = list[i];
        ActionUnit au;
        au.number = n["au"].integer();
        if (au.number < 1 || au.number > 99) n["au"].fail("must be a FACS number 1..99");
        if (!seen.insert(au.number).second) n["au"].fail("duplicate action unit");
        au.name = n["name"].string();
        const JsonFile::Node ms = n["muscles"];
        if (!ms.is_object()) ms.fail("must be an object of muscle name -> activation");
        for (auto it = ms.json().begin(); it != ms.json().end(); ++it) {
            const double w = ms[it.key()].number(0.0, 2.0);
            if (muscles.find(it.key()) >= 0) {
                au.muscles.emplace_back(it.key(), w);
            } else if (muscles.find(it.key() + "_l") >= 0 && muscles.find(it.key() + "_r") >= 0) {
                au.muscles.emplace_back(it.key() + "_l", w);
                au.muscles.emplace_back(it.key() + "_r", w);
            } else {
                ms[it.key()].fail("no muscle " + it.key() + " in " + muscles.path);
            }
        }
        au.jaw_deg = n.has("jaw_deg") ? n["jaw_deg"].number(-10.0, 45.0) : 0.0;
        au.lids = n.has("lids") ? n["lids"].number(-1.0, 1.0) : 0.0;  // < 0 opens (AU 5)
        au.jaw_forward_mm = n.has("jaw_forward_mm") ? n["jaw_forward_mm"].number(0.0, 20.0) : 0.0;
        au.jaw_lateral_mm = n.has("jaw_lateral_mm") ? n["jaw_lateral_mm"].number(0.0, 20.0) : 0.0;
        au.lips_closed_jaw_deg = n.has("lips_closed_jaw_deg") ? n["lips_closed_jaw_deg"].number(0.0, 45.0) : 0.0;
        if (n.has("gaze") && n.has("lid_margins"))
            n["lid_margins"].fail("the lid margins' motion is given once: gaze (the eyes turning) or lid_margins");
        for (const char* key : {"gaze", "lid_margins"})
            if (n.has(key)) read_margins(n[key], "[x, y] (mm, x toward the subject's left, y up)", 15.0, au.gaze_mm);
        if (n.has("lip_roll")) read_margins(n["lip_roll"], "[y, z] (mm, y up, z forward)", 20.0, au.lip_roll_mm);
        au.puff_mm = n.has("puff_mm") ? n["puff_mm"].number(0.0, 40.0) : 0.0;
        au.tongue_out_mm = n.has("tongue_out_mm") ? n["tongue_out_mm"].number(0.0, 60.0) : 0.0;
        if (au.shows_tongue()) au.tongue_lift_mm = n["tongue_lift_mm"].number(0.0, 30.0);  // required with it
        if (au.sideways() && (au.jaw_deg != 0 || au.jaw_forward_mm != 0 || au.lips_closed_jaw_deg != 0 || au.lids != 0 ||
                              au.gazes() || au.rolls_lips() || au.puffs() || au.shows_tongue() || !au.muscles.empty()))
            n["jaw_lateral_mm"].fail("a sideways unit moves the jaw only (its side is the direction; muscles, lids "
                                     "or other jaw motions would be one-sided)");
        t.action_units.push_back(au);
    }
    return t;
}

FacsTable::JawMoveReferences FacsTable::jaw_move_references() const {
    JawMoveReferences r;
    for (const ActionUnit& au : action_units) {
        r.forward_mm = std::max(r.forward_mm, au.jaw_forward_mm);
        r.lateral_mm = std::max(r.lateral_mm, au.jaw_lateral_mm);
        r.lips_closed_jaw_deg = std::max(r.lips_closed_jaw_deg, au.lips_closed_jaw_deg);
        r.puff_mm = std::max(r.puff_mm, au.puff_mm);
        if (au.tongue_out_mm > r.tongue_out_mm) {
            r.tongue_out_mm = au.tongue_out_mm;
            r.tongue_lift_mm = au.tongue_lift_mm;
        }
    }
    return r;
}

std::string gaze_field_name(char eye, int component) {
    static const char* const parts[4] = {"upper_x", "upper_y", "lower_x", "lower_y"};
    return std::string("gaze_") + eye + "_" + parts[component & 3];
}

std::string lip_roll_field_name(int component) {
    static const char* const parts[4] = {"upper_y", "upper_z", "lower_y", "lower_z"};
    return std::string("lip_roll_") + parts[component & 3];
}

FacsTable default_facs(const MuscleTemplate& muscles) { return load_facs(data_path("facs.json"), muscles); }

}  // namespace mimik
