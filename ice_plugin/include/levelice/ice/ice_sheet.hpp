// The ice sheet as the engine sees it: properties (immutable), the ice edge
// (mutable state) and the three operations of one step (DESIGN.md):
//   prepare(pose)          refine the edge near the hull (before the step)
//   evaluate(pose, nu)     contacts + loads, pure: called by every iteration
//   commit(eval, ...)      bending failures and crushed-ice clearing, once
#pragma once

#include "levelice/ice/breaking.hpp"
#include "levelice/ice/icebreaking.hpp"
#include "levelice/ice/ice_edge.hpp"

#include <utility>
#include <vector>

namespace levelice {

struct IceEvaluation {
  ContactSet contacts;
  IceLoads loads;
};

class IceSheet {
 public:
  IceSheet(const IceModel& model, IceEdge edge) : model_(model), edge_(std::move(edge)) {}

  /// The initial level-ice edge of MODEL.md §3: a straight line through
  /// `point_E`, at `inclination` (rad) to the normal of the ship's track
  /// direction `track_heading` (rad), extending `half_width` (m) either way,
  /// with intact ice on the far side (ahead of the ship).
  static IceSheet straight(const IceModel& model, const Vec2& point_E, double track_heading,
                           double inclination, double half_width, double spacing);

  const IceModel& model() const { return model_; }
  const IceEdge& edge() const { return edge_; }
  IceEdge& edge() { return edge_; }

  /// Refines the edge to its spacing within `margin` (m) of the hull's box.
  std::size_t prepare(const Hull& hull, const Pose2& pose, double margin);
  /// Pure: contacts and loads at (pose, nu).
  IceEvaluation evaluate(const Hull& hull, const Pose2& pose, const Twist2& nu) const;
  /// Commits bending failures and clears crushed ice; the breaks are
  /// appended to the log (see take_breaks()).
  CommitStats commit(const Hull& hull, const IceEvaluation& eval, const Pose2& pose,
                     const Twist2& nu, double time);

  /// Breaks since the last call (the caller records them).
  std::vector<BreakEvent> take_breaks() { return std::exchange(breaks_, {}); }
  const std::vector<BreakEvent>& pending_breaks() const { return breaks_; }

  Vec2 drift_E{0, 0};   ///< ice velocity in E, m/s (zero: still ice)

 private:
  IceModel model_;
  IceEdge edge_;
  mutable ContactScratch scratch_;
  std::vector<BreakEvent> breaks_;
};

}  // namespace levelice
