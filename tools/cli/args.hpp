// Parsing of list and range arguments: "2,5" and "FROM:TO:STEP".
#pragma once

#include <string>
#include <vector>

namespace levelice::cli {

/// "a,b,c" -> {a, b, c}; "FROM:TO:STEP" -> FROM, FROM+STEP, ... up to TO
/// (inclusive within STEP/1000; values computed as FROM + k STEP, so they
/// do not drift).  InputError naming `option` on anything else, an empty
/// list, a non-positive step or more than 10000 values.
std::vector<double> parse_values(const std::string& option, const std::string& text);

}  // namespace levelice::cli
