#include "bake/facial_motion.hpp"

#include "core/error.hpp"
#include "core/json_file.hpp"

#include <algorithm>
#include <cmath>

namespace mimik {

FacialMotionData load_facial_motion(const std::string& path) {
    const JsonFile file = JsonFile::load(path);
    const JsonFile::Node root = file.node();
    if (root["format"].string() != "mimik-facial-motion") root["format"].fail("must be \"mimik-facial-motion\"");
    if (root["version"].integer() != 1) root["version"].fail("unsupported version (this baker reads 1)");
    FacialMotionData d;
    d.path = path;
    const JsonFile::Node studies = root["studies"];
    if (!studies.is_object()) studies.fail("must be an object of study id -> citation");
    const JsonFile::Node rows = root["displacements"];
    if (!rows.is_array()) rows.fail("must be an array");
    for (size_t i = 0; i < rows.size(); ++i) {
        const JsonFile::Node r = rows[i];
        MotionMeasurement m;
        m.movement = r["movement"].string();
        m.action_units = r["action_units"].string();
        m.landmark = r["landmark"].string();
        m.study = r["study"].string();
        if (!studies.has(m.study)) r["study"].fail("names no entry of \"studies\"");
        m.calibrate = r.has("calibrate") && r["calibrate"].boolean();
        if (r.has("direction")) m.direction = r["direction"].string();
        if (r.has("sd_mm")) {
            m.mean_mm = r["mean_mm"].number(0.0, 200.0);
            const double sd = r["sd_mm"].number(0.0, 100.0);
            m.lo_mm = std::max(0.0, m.mean_mm - sd);
            m.hi_mm = m.mean_mm + sd;
        } else if (r.has("range_mm")) {
            const JsonFile::Node rg = r["range_mm"];
            if (!rg.is_array() || rg.size() != 2) rg.fail("must be [low, high] (mm)");
            m.lo_mm = rg[0].number(0.0, 200.0);
            m.hi_mm = rg[1].number(m.lo_mm, 200.0);
            m.mean_mm = r.has("mean_mm") ? r["mean_mm"].number(m.lo_mm, m.hi_mm) : 0.5 * (m.lo_mm + m.hi_mm);
        } else if (r.has("max_mm")) {
            m.hi_mm = r["max_mm"].number(0.0, 200.0);
            m.mean_mm = 0.5 * m.hi_mm;
        } else {
            r.fail("needs mean_mm with sd_mm, range_mm or max_mm");
        }
        if (m.calibrate && !r.has("sd_mm")) r["calibrate"].fail("a calibration row needs mean_mm and sd_mm");
        d.displacements.push_back(m);
    }
    const JsonFile::Node jaw = root["jaw"];
    d.au26_deg = jaw["au26_deg"]["value"].number(0.5, 45.0);
    d.au27_deg = jaw["au27_deg"]["value"].number(d.au26_deg, 60.0);
    d.incisal_radius_mm = jaw["incisal_radius_mm"]["value"].number(20.0, 200.0);
    d.au26_opening_mm = jaw["au26_opening_mm"]["value"].number(1.0, 80.0);
    const JsonFile::Node tongue = root["tongue"];
    d.tongue_out_mm = tongue["protrusion_stretch"]["value"].number(0.0, 1.0) *
                      tongue["measured_length_mm"]["value"].number(1.0, 120.0);
    d.tongue_lift_mm = 0.5 * d.au26_opening_mm;
    d.specific_tension_kpa = root["muscles"]["specific_tension_kpa"]["value"].number(1.0, 2000.0);
    const JsonFile::Node forces = root["muscles"]["sphincter_forces"];
    if (!forces.is_array()) forces.fail("must be an array of {group, mean_n | range_n, study}");
    for (size_t i = 0; i < forces.size(); ++i) {
        const JsonFile::Node f = forces[i];
        FacialMotionData::SphincterForce sf;
        sf.group = f["group"].string();
        if (!studies.has(f["study"].string())) f["study"].fail("names no entry of \"studies\"");
        if (f.has("mean_n")) {
            sf.force_n = f["mean_n"].number(1e-3, 100.0);
        } else {
            const JsonFile::Node rg = f["range_n"];
            if (!rg.is_array() || rg.size() != 2) rg.fail("must be [low, high] (N)");
            const double lo = rg[0].number(1e-3, 100.0), hi = rg[1].number(lo, 100.0);
            sf.force_n = std::sqrt(lo * hi);
        }
        d.sphincter_forces.push_back(sf);
    }
    return d;
}

FacialMotionData default_facial_motion() { return load_facial_motion(data_path("facial_motion.json")); }

}  // namespace mimik
