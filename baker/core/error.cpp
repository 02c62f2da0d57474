#include "core/error.hpp"

#include <charconv>
#include <cmath>

namespace mimik {

std::string describe(const std::string& file, const std::string& field,
                     const std::string& message, const std::string& value) {
    std::string s;
    if (!file.empty()) s += file + ": ";
    if (!field.empty()) s += field + ": ";
    s += message;
    if (!value.empty()) s += " (got " + value + ")";
    return s;
}

void fail_input(const std::string& file, const std::string& field, const std::string& message,
                const std::string& value) {
    throw Error(ErrorKind::Input, describe(file, field, message, value));
}

std::string number_text(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    return std::string(text, result.ptr);
}

}  // namespace mimik
