// Status → exit code (DESIGN.md §11).
#include "octex_cli/exit_codes.h"

namespace octex::cli {

int exitCodeFor(const Status& status) {
    switch (status.code()) {
        case Errc::Ok: return kExitOk;
        case Errc::Io: return kExitSystem;
        case Errc::Usage: return kExitUsage;
        case Errc::InvalidArgument:  // a value the tool passed the library unchecked: its bug
        case Errc::InvalidData:
        case Errc::Unsupported:
        case Errc::LimitExceeded:
        case Errc::Internal: return kExitInvalid;
    }
    return kExitInvalid;
}

}  // namespace octex::cli
