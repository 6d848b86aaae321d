#pragma once
#include <stdexcept>
#include <string>

namespace gantryplan {

// Bad user input (file, field, value). The message names the file and field; the CLI prints it on
// one line and exits non-zero.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace gantryplan
