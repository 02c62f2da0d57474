#pragma once
// Errors of the baker. Every failure the user can cause is a mimik::Error with a
// category; the CLI maps each category to its own exit code, and the message
// names the file, the field and the value that were wrong.

#include <stdexcept>
#include <string>

namespace mimik {

enum class ErrorKind {
    Usage = 2,      // bad command line or config
    Input = 3,      // an input file is missing, unreadable or invalid
    Numerical = 4,  // singular system, failed convergence, non-finite result
    Io = 5,         // an output could not be written
    Internal = 70   // a bug
};

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message)
        : std::runtime_error(message), kind_(kind) {}
    ErrorKind kind() const { return kind_; }
    int exit_code() const { return static_cast<int>(kind_); }

private:
    ErrorKind kind_;
};

// "file: field: message (value)" with empty parts left out.
std::string describe(const std::string& file, const std::string& field,
                     const std::string& message, const std::string& value = {});

// A value read from a file, for an error message: the shortest text that reads
// back as the same double ("3", "2.5", "3e+44", "nan", "-inf"). Any double is
// safe here, however far outside the range of an integer type.
std::string number_text(double value);

[[noreturn]] void fail_input(const std::string& file, const std::string& field,
                             const std::string& message, const std::string& value = {});

}  // namespace mimik
