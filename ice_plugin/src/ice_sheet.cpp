#include "levelice/ice/ice_sheet.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

namespace levelice {
namespace {

using Clock = std::chrono::steady_clock;

// Adds the time since `t0` to `acc` and restarts `t0` (when timing is on).
void lap(bool on, Clock::time_point& t0, double& acc) {
  if (!on) return;
  const Clock::time_point t1 = Clock::now();
  acc += std::chrono::duration<double>(t1 - t0).count();
  t0 = t1;
}

Clock::time_point start(bool on) { return on ? Clock::now() : Clock::time_point{}; }

}  // namespace

IceSheet IceSheet::straight(const IceModel& model, const Vec2& point_E, double track_heading,
                            double inclination, double half_width, double spacing) {
  // walking direction with the ice on its left: the track direction turned
  // by -90 deg, then inclined
  const double a = track_heading - 0.5 * std::numbers::pi + inclination;
  const Vec2 d(std::cos(a), std::sin(a));
  return IceSheet(model, IceEdge(point_E - half_width * d, point_E + half_width * d, spacing));
}

std::size_t IceSheet::prepare(const Hull& hull, const Pose2& pose, double margin) {
  Clock::time_point t = start(timing_);
  Box2 box = hull_box_earth(hull, pose);
  box.inflate(margin);
  const std::size_t added = edge_.refine(box);
  cache_.follow(edge_, hull);
  edge_.clear_edit_log();
  lap(timing_, t, profile_.refine_s);
  profile_.refined_nodes += static_cast<long>(added);
  return added;
}

std::size_t IceSheet::forget_far(const Hull& hull, const Vec2& centre_E, double keep_distance,
                                 double tolerance) {
  Clock::time_point t = start(timing_);
  const std::size_t removed = edge_.forget_far(centre_E, keep_distance, tolerance);
  edge_.release_freed();
  cache_.follow(edge_, hull);
  edge_.clear_edit_log();
  lap(timing_, t, profile_.forget_s);
  profile_.forgotten_nodes += static_cast<long>(removed);
  return removed;
}

IceEvaluation IceSheet::evaluate(const Hull& hull, const Pose2& pose, const Twist2& nu) const {
  IceEvaluation e;
  evaluate(hull, pose, nu, e);
  return e;
}

void IceSheet::evaluate(const Hull& hull, const Pose2& pose, const Twist2& nu,
                        IceEvaluation& e) const {
  Clock::time_point t = start(timing_);
  const long rebuilds = cache_.rebuilds(), repeated = cache_.repeated();
  find_contacts(edge_, hull, pose, cache_, e.contacts);
  lap(timing_, t, profile_.contacts_s);
  evaluate_icebreaking(model_, hull, edge_, e.contacts, pose, nu, drift_E, e.loads, &memo_);
  lap(timing_, t, profile_.loads_s);
  ++profile_.evaluations;
  profile_.tested_nodes += static_cast<long>(e.contacts.candidates);
  profile_.cache_rebuilds += cache_.rebuilds() - rebuilds;
  profile_.repeated_searches += cache_.repeated() - repeated;
  profile_.contact_nodes += static_cast<long>(e.contacts.nodes_in_contact());
}

CommitStats IceSheet::commit(const Hull& hull, const IceEvaluation& eval, const Pose2& pose,
                             const Twist2& nu, double time) {
  Clock::time_point t = start(timing_);
  const CommitStats st = commit_step(edge_, hull, eval.contacts, eval.loads, pose, nu, time,
                                     &breaks_, drift_E, CommitMemos{&cache_, &memo_});
  cache_.follow(edge_, hull);
  edge_.clear_edit_log();
  lap(timing_, t, profile_.commit_s);
  ++profile_.commits;
  return st;
}

}  // namespace levelice
