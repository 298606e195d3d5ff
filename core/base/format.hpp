#pragma once
/// Number formatting for error messages: shortest round-trip text of a double ("2.1e-05").

#include <string>

namespace rhizo {

/// Shortest text that reads back to the same double; "nan", "inf", "-inf" for non-finite values.
std::string fmt(double value);

}  // namespace rhizo
