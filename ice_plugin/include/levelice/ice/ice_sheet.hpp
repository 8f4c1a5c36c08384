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

/// Where the ice operations spend their time (STYLE.md 13): wall time per
/// stage (steady_clock, s) and counters, accumulated since construction.
/// Reading the clock never changes a result; IceSheet::set_timing(false)
/// stops the clock reads (the counters still count).
struct IceProfile {
  double refine_s = 0;     ///< prepare(): refinement of the edge near the hull
  double contacts_s = 0;   ///< evaluate(): find_contacts (broadphase, point in hull, zones)
  double loads_s = 0;      ///< evaluate(): evaluate_icebreaking (areas, forces, wedges)
  double commit_s = 0;     ///< commit(): wedge removal and crushed-ice clearing
  long evaluations = 0;    ///< evaluate() calls
  long contact_nodes = 0;  ///< ice nodes in contact, over all evaluations
  long tested_nodes = 0;   ///< nodes tested against the hull polygon, over all evaluations
  long cache_rebuilds = 0; ///< rebuilds of the contact cache (ContactCache)
  long repeated_searches = 0;  ///< contact searches that took the last one's nodes untested (ContactCache)
  long commits = 0;        ///< commit() calls
  long refined_nodes = 0;  ///< nodes added by prepare()
  long forgotten_nodes = 0;  ///< nodes removed by forget_far()
  double forget_s = 0;     ///< forget_far()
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
  /// Same, into `out` (its buffers are reused: no allocation once warm).
  void evaluate(const Hull& hull, const Pose2& pose, const Twist2& nu, IceEvaluation& out) const;
  /// Forgets detail of the ice farther than keep_distance from centre_E
  /// (IceEdge::forget_far); returns the nodes removed.
  std::size_t forget_far(const Hull& hull, const Vec2& centre_E, double keep_distance,
                         double tolerance);
  /// Commits bending failures and clears crushed ice; the breaks are
  /// appended to the log (see take_breaks()).
  CommitStats commit(const Hull& hull, const IceEvaluation& eval, const Pose2& pose,
                     const Twist2& nu, double time);

  const IceProfile& profile() const { return profile_; }
  /// Turns the stage clock on or off (on by default); counters always count.
  void set_timing(bool on) { timing_ = on; }

  /// Breaks since the last call (the caller records them).
  std::vector<BreakEvent> take_breaks() { return std::exchange(breaks_, {}); }
  const std::vector<BreakEvent>& pending_breaks() const { return breaks_; }

  Vec2 drift_E{0, 0};   ///< ice velocity in E, m/s (zero: still ice)

 private:
  IceModel model_;
  IceEdge edge_;
  mutable ContactCache cache_;
  mutable LoadsMemo memo_;   // nearest-segment memos of evaluate (a speed-up only)
  mutable IceProfile profile_;
  bool timing_ = true;
  std::vector<BreakEvent> breaks_;
};

}  // namespace levelice
