#pragma once
// The basis emotions as FACS recipes (formats/emotions.json, EMFACS
// prototypes), e.g. "1+2+5B+26", and their muscle activations.

#include "muscles/facs_table.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace mimik {

struct EmotionTerm {
    int au = 0;
    char letter = 'E';      // FACS intensity letter
    double intensity = 1;   // its fraction (facs intensities)
};

struct Emotion {
    std::string name;
    std::string recipe;  // as written, e.g. "1+2+5B+26" (may be empty with explicit muscles)
    std::vector<EmotionTerm> terms;
    bool jaw = false;    // apply the recipe's jaw rotation
    // Explicit muscle activations (full muscle names), e.g. saved by mimik-editor:
    // they take the place of the recipe, and jaw_deg the place of its jaw angle.
    std::vector<std::pair<std::string, double>> muscles;
    bool explicit_muscles = false;
    double jaw_deg = 0;
    std::string where;   // "file: emotions[i]" for error messages
};

struct EmotionSet {
    std::string path;
    std::vector<Emotion> emotions;
    const Emotion* find(const std::string& name) const;
};

// Parses "1+2+5B+26" against the table; throws Error(Input) naming `file` and
// `field` for a malformed term or an action unit the table lacks.
std::vector<EmotionTerm> parse_facs_recipe(const std::string& recipe, const FacsTable& facs,
                                           const std::string& file, const std::string& field);

// Reads and validates formats/emotions.json against the FACS table.
EmotionSet load_emotions(const std::string& path, const FacsTable& facs);
EmotionSet default_emotions(const FacsTable& facs);

// Activations of the muscles (in the order of muscle_names) and jaw angle of a
// weighted sum of action units (or of an emotion's explicit muscles; an unknown
// muscle name throws Error(Input) naming the file and the field): activation_m = sum_t intensity_t * weight(AU_t, m).
// Linear, unclamped, so that every field built from it is a superposition.
struct Activation {
    Eigen::VectorXd muscles;  // #muscles
    double jaw_deg = 0;
    double jaw_forward_mm = 0;       // protrusion (mm)
    double jaw_lateral_mm = 0;       // laterotrusion, + toward the subject's left (mm; lateral units only)
    double lips_closed_jaw_deg = 0;  // lips held closed against this jaw angle (degrees)
    double lid_l = 0, lid_r = 0;  // eyelid closure (0 .. 1) of the subject's left / right eye
    std::array<double, 4> gaze_l{}, gaze_r{};  // lid margins' gaze motion per eye (ActionUnit::gaze_mm, mm)
    std::array<double, 4> lip_roll{};  // lip margins' roll (ActionUnit::lip_roll_mm, mm)
    double puff_mm = 0;                // the puff's largest motion (ActionUnit::puff_mm, mm)
    double tongue_out_mm = 0;          // the tongue's show (ActionUnit::tongue_out_mm, mm)
};
Activation terms_activation(const std::vector<EmotionTerm>& terms, const FacsTable& facs,
                            const std::vector<std::string>& muscle_names, bool with_jaw);
Activation emotion_activation(const Emotion& emotion, const FacsTable& facs,
                              const std::vector<std::string>& muscle_names);

}  // namespace mimik
