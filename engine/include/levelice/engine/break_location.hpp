// Locating a bending failure inside a step (MODEL.md §8, §10.2): the time at
// which the first contact zone reaches FV = Pf, as a root of
// g(f) = max over zones of FV/Pf - 1 in the fraction f of the step.
//
// Illinois regula falsi (Dowell & Jarratt 1971) on a bracket
// g(lo) < 0 <= g(hi): the secant through the bracket's ends, kept 1 % of
// the bracket inside it, and the end that stays twice in a row has its g
// halved (so the bracket shrinks from both sides, which plain regula falsi
// does not).  The bracket is kept, so the result is always a point where
// g >= 0: the break is committed at or just after the failure, never before.
// With one root in the bracket (g monotone there) it is that root; with
// several, one of them.  With an excess tolerance the search also stops
// once g(hi) <= that tolerance (a break committed at most that fraction
// above its failure load), and each secant aims at half of it, so a nearly
// linear g is done in one trial instead of closing the bracket's far end.
#pragma once

#include <algorithm>

namespace levelice {

struct FailureBracket {
  double lo = 0, hi = 0;     ///< the bracket (s, or a fraction of the step)
  double g_lo = 0, g_hi = 0; ///< g(lo) < 0 <= g(hi)
};

/// Shrinks `b` by at most `max_iterations` trials while hi - lo > tolerance
/// and g at the upper end exceeds `excess_tolerance`, and returns b.hi.
/// `trial(f)` evaluates g at f (e.g. advances the ship by f); `on_upper()`
/// is called right after a trial that became the new upper end (the caller
/// keeps that trial's state as the one to commit).  With g = FV/Pf - 1 the
/// second criterion stops once the state to commit overshoots the failure
/// load by at most excess_tolerance (a fraction of Pf); 0 leaves only the
/// bracket's width.
template <class Trial, class OnUpper>
double locate_failure(FailureBracket& b, double tolerance, int max_iterations, Trial&& trial, OnUpper&& on_upper,
                      double excess_tolerance = 0) {
  int side = 0;             // which end moved last: +1 upper, -1 lower
  double excess = b.g_hi;   // g at the upper end (b.g_hi is scaled by the Illinois step)
  auto open = [&] { return (b.hi - b.lo) > tolerance && (excess_tolerance <= 0 || excess > excess_tolerance); };
  for (int it = 0; it < max_iterations && open(); ++it) {
    // the secant's root of g - target: aim at half the allowed excess above
    // g = 0 (so a nearly linear g lands inside (0, excess_tolerance] at once)
    const double target = std::min(0.5 * excess_tolerance, 0.5 * b.g_hi);
    double f = (b.lo * (b.g_hi - target) - b.hi * (b.g_lo - target)) / (b.g_hi - b.g_lo);
    f = std::clamp(f, b.lo + 0.01 * (b.hi - b.lo), b.hi - 0.01 * (b.hi - b.lo));
    const double g = trial(f);
    if (g >= 0) {
      b.hi = f;
      b.g_hi = g;
      excess = g;
      on_upper();
      if (side == 1) b.g_lo *= 0.5;   // Illinois: the lower end stayed twice
      side = 1;
    } else {
      b.lo = f;
      b.g_lo = g;
      if (side == -1) b.g_hi *= 0.5;
      side = -1;
    }
  }
  return b.hi;
}

}  // namespace levelice
