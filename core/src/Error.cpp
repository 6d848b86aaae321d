#include "gantryplan/core/Error.h"

namespace gantryplan {

std::string toString(ErrorCategory category) {
    switch (category) {
        case ErrorCategory::Input: return "input";
        case ErrorCategory::Infeasible: return "infeasible";
        case ErrorCategory::Io: return "io";
        case ErrorCategory::Internal: return "internal";
    }
    return "internal";
}

}  // namespace gantryplan
