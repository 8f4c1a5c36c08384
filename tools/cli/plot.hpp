// Plots with gnuplot (Debian's gnuplot-nox, tools/setup-debian.sh).
//
// Each figure is a gnuplot script written beside its data (DIR/<name>.gp, so
// that a reader can restyle it and rerun `gnuplot <name>.gp` in DIR) and run
// with DIR as the working directory, data files named relative to it.  The
// script writes "<png>.partial", renamed to <png> when gnuplot succeeded, so a
// failed plot never leaves a PNG that looks whole.  pngcairo output was the
// same bytes on reruns here, but PNG bytes are not part of any test.
#pragma once

#include "output.hpp"

#include <string>
#include <vector>

namespace levelice::cli {

/// gnuplot's single-quoted string literal of `s` ('' for a quote).
std::string gp_quote(const std::string& s);

/// Common preamble: pngcairo terminal of width x height pixels, UTF-8, the
/// CSV separator, a light grid; and `set output '<png>.partial'`.
std::string gp_preamble(const std::string& png, int width = 1200, int height = 800);

/// Writes dir/<script_name> and runs gnuplot on it in `dir`; then renames
/// each of `pngs` from "<png>.partial".  Throws IoError when gnuplot is
/// missing (naming the package), fails (with its exit status; its own
/// messages went to stderr) or did not write a PNG.
void run_gnuplot(const fs::path& dir, const std::string& script_name, const std::string& script,
                 const std::vector<std::string>& pngs);

/// Reads a CSV header line and returns the 1-based column of `name`, or 0.
int csv_column(const std::vector<std::string>& header, const std::string& name);
/// The header of a CSV file, split at commas (IoError if unreadable).
std::vector<std::string> csv_header(const fs::path& file);

}  // namespace levelice::cli
