#include "levelice/ice/ice_sheet.hpp"

#include <cmath>
#include <numbers>
#include <utility>

namespace levelice {

IceSheet IceSheet::straight(const IceModel& model, const Vec2& point_E, double track_heading,
                            double inclination, double half_width, double spacing) {
  // walking direction with the ice on its left: the track direction turned
  // by -90 deg, then inclined
  const double a = track_heading - 0.5 * std::numbers::pi + inclination;
  const Vec2 d(std::cos(a), std::sin(a));
  return IceSheet(model, IceEdge(point_E - half_width * d, point_E + half_width * d, spacing));
}

std::size_t IceSheet::prepare(const Hull& hull, const Pose2& pose, double margin) {
  Box2 box = hull_box_earth(hull, pose);
  box.inflate(margin);
  return edge_.refine(box);
}

IceEvaluation IceSheet::evaluate(const Hull& hull, const Pose2& pose, const Twist2& nu) const {
  IceEvaluation e;
  e.contacts = find_contacts(edge_, hull, pose, &scratch_);
  e.loads = evaluate_icebreaking(model_, hull, edge_, e.contacts, pose, nu, drift_E);
  return e;
}

CommitStats IceSheet::commit(const Hull& hull, const IceEvaluation& eval, const Pose2& pose,
                             const Twist2& nu, double time) {
  return commit_step(edge_, hull, eval.contacts, eval.loads, pose, nu, time, &breaks_,
                     drift_E);
}

}  // namespace levelice
