#include "acquire/common/face_landmarks.hpp"

#include <cmath>
#include <cstdio>

namespace mimik {

namespace {

std::string ibug_name(int i) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "ibug_%02d", i);
    return buf;
}

}  // namespace

void add_canonical_landmarks(Landmarks& lm) {
    auto has = [&](int i) { return lm.count(ibug_name(i)) > 0; };
    auto at = [&](int i) { return lm.at(ibug_name(i)); };
    auto set = [&](const std::string& name, int i) {
        if (!lm.count(name) && has(i)) lm[name] = at(i);
    };
    auto mean = [&](const std::string& name, int first, int count) {
        if (lm.count(name)) return;
        Eigen::Vector3d s = Eigen::Vector3d::Zero();
        for (int i = first; i < first + count; ++i) {
            if (!has(i)) return;
            s += at(i);
        }
        lm[name] = s / count;
    };
    set("nose_tip", 30);
    set("nasion", 27);
    set("subnasale", 33);
    set("chin", 8);
    set("pogonion", 8);
    set("eye_outer_r", 36);
    set("eye_inner_r", 39);
    set("eye_inner_l", 42);
    set("eye_outer_l", 45);
    mean("eye_center_r", 36, 6);
    mean("eye_center_l", 42, 6);
    set("brow_outer_r", 17);
    set("brow_inner_r", 21);
    set("brow_inner_l", 22);
    set("brow_outer_l", 26);
    // The brows' contour between their ends, inner to outer (muscle insertions
    // on the brow follow it: formats/muscles.json "through").
    set("brow_arc_1_r", 20);
    set("brow_arc_2_r", 19);
    set("brow_arc_3_r", 18);
    set("brow_arc_1_l", 23);
    set("brow_arc_2_l", 24);
    set("brow_arc_3_l", 25);
    set("mouth_corner_r", 48);
    set("mouth_corner_l", 54);
    set("lip_upper", 51);
    set("lip_lower", 57);
    if (!lm.count("eye_center_l") && lm.count("eye_inner_l") && lm.count("eye_outer_l"))
        lm["eye_center_l"] = (lm["eye_inner_l"] + lm["eye_outer_l"]) / 2;
    if (!lm.count("eye_center_r") && lm.count("eye_inner_r") && lm.count("eye_outer_r"))
        lm["eye_center_r"] = (lm["eye_inner_r"] + lm["eye_outer_r"]) / 2;
}

FacePlausibility check_face_plausibility(const Landmarks& lm) {
    FacePlausibility r;
    auto get = [&](const char* a, const char* b, Eigen::Vector3d* p) {
        if (lm.count(a)) *p = lm.at(a);
        else if (b && lm.count(b)) *p = lm.at(b);
        else return false;
        return true;
    };
    Eigen::Vector3d nose, chin, el, er, ml, mr;
    if (!get("nose_tip", nullptr, &nose) || !get("chin", nullptr, &chin) || !get("eye_inner_l", "eye_center_l", &el) ||
        !get("eye_inner_r", "eye_center_r", &er) || !get("mouth_corner_l", nullptr, &ml) ||
        !get("mouth_corner_r", nullptr, &mr)) {
        r.failed = "landmarks missing (nose_tip, chin, eyes, mouth corners)";
        r.seen = "too few landmarks";
        return r;
    }
    const Eigen::Vector3d eyes = 0.5 * (el + er), mouth = 0.5 * (ml + mr);
    const double front = nose.z() - eyes.z(), below = eyes.y() - nose.y(), mouth_below = eyes.y() - mouth.y();
    const double chin_below = mouth.y() - chin.y();
    const double dl = (nose - el).norm(), dr = (nose - er).norm();
    const double asym = std::abs(dl - dr) / (0.5 * (dl + dr));
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "nose tip %.0f mm in front of the eyes and %.0f mm below them, mouth %.0f mm below the eyes, chin "
                  "%.0f mm below the mouth, left eye %.0f mm toward +x of the right, nose-eye distances %.0f / %.0f mm",
                  front, below, mouth_below, chin_below, el.x() - er.x(), dl, dr);
    r.seen = buf;
    if (!(front > 5)) r.failed = "the nose tip is not in front of the eyes";
    else if (!(below > 10)) r.failed = "the nose tip is not below the eyes";
    else if (!(mouth_below > below)) r.failed = "the mouth is not below the nose";
    else if (!(chin_below > 10)) r.failed = "the chin is not the lowest point of the face";
    else if (!(el.x() > er.x()) || !(ml.x() > mr.x())) r.failed = "left and right are swapped (a mirror image)";
    else if (!(asym < 0.25)) r.failed = "the face is not left/right symmetric";
    r.ok = r.failed.empty();
    return r;
}

}  // namespace mimik
