// levelice: the one number formatter and the input checks of every layer
// (beside error.hpp).  Every check throws InputError(where, key, message)
// with one message shape:
//     "<where>: <key>: must be <allowed> (got <value> <unit>)"
// e.g. "scenes/ships/x.toml: ice.thickness: must be > 0 m (got -1 m)".
// Values are written by format_number, the shortest decimal that reads back
// to the same double, so a value read from a file is shown as it was written.
#pragma once

#include "levelice/error.hpp"

#include <numbers>
#include <string>
#include <string_view>

namespace levelice {

/// The one conversion between degrees (files, messages, outputs) and radians
/// (inside).  The loader has converted with exactly this arithmetic since the
/// first release, so results stay the same bits.
inline constexpr double deg_to_rad(double deg) { return deg / 180.0 * std::numbers::pi; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

/// Shortest decimal form that reads back to the same double ("nan", "inf", "-inf").
std::string format_number(double v);

/// The bytes of std::to_chars(first, first + 32, v) (the shortest round
/// trip, in fixed or exponent form, whichever is shorter), written from
/// `first` (32 bytes suffice); returns the end.  Faster for the doubles of
/// a time series: those in [2^-48, 2^52) are converted here, exactly (the
/// shortest digits, the nearest to v among them, ties to even), the rest by
/// std::to_chars.
char* write_number(char* first, double v);

/// An angle given in rad, in degrees rounded to 1e-9 deg (so that pi/2 shows as 90, not 90.00000000000001).
double rounded_degrees(double rad);
/// format_number(rounded_degrees(rad)).
std::string format_degrees(double rad);

/// format_number(v) and the unit after a space ("-1 m"); no unit: the number alone.
std::string format_quantity(double v, std::string_view unit = "");

/// Throws InputError(where, key, "must be <allowed> (got <v> <unit>)") unless ok and v is finite
/// (no allowed range holds NaN or infinity).
void require_value(bool ok, double v, const std::string& where, const std::string& key, std::string_view allowed,
                   std::string_view unit = "");

/// v finite.
void require_finite(double v, const std::string& where, const std::string& key, std::string_view unit = "");
/// v finite and > 0.
void require_positive(double v, const std::string& where, const std::string& key, std::string_view unit = "");
/// v finite and >= 0.
void require_non_negative(double v, const std::string& where, const std::string& key, std::string_view unit = "");
/// v finite and in [lo, hi].
void require_in(double v, double lo, double hi, const std::string& where, const std::string& key,
                std::string_view unit = "");

}  // namespace levelice
