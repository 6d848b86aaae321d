#pragma once
// The one error type of gantryplan. The category is set where the error happens (the place that
// knows whether a file was bad, a plan impossible or the program wrong); the CLI maps categories
// to exit codes in one place (apps/ExitCodes.h). Messages are one line that name the file and
// field, or the option, they are about.
#include <stdexcept>
#include <string>

namespace gantryplan {

enum class ErrorCategory {
    Input,       // a bad file, field, option or value: the user can fix the input
    Infeasible,  // valid input that admits no answer (no collision-free path, no solution in the limits)
    Io,          // the file system or network refused: cannot create, write, rename or read a path; a lost peer
    Internal,    // a bug: a broken invariant, a solver's invalid solution
};
std::string toString(ErrorCategory category);

class Error : public std::runtime_error {
public:
    Error(ErrorCategory category, const std::string& message) : std::runtime_error(message), category_(category) {}
    ErrorCategory category() const { return category_; }

private:
    ErrorCategory category_;
};

// Shorthands that fix the category at the throw site (catch Error, or one of these to react to
// just that kind).
struct InputError : Error {
    explicit InputError(const std::string& message) : Error(ErrorCategory::Input, message) {}
};
struct InfeasibleError : Error {
    explicit InfeasibleError(const std::string& message) : Error(ErrorCategory::Infeasible, message) {}
};
struct IoError : Error {
    explicit IoError(const std::string& message) : Error(ErrorCategory::Io, message) {}
};
struct InternalError : Error {
    explicit InternalError(const std::string& message) : Error(ErrorCategory::Internal, message) {}
};

}  // namespace gantryplan
