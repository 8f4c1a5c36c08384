// Bending failure and the ice edge update (MODEL.md §4.4, §4.9), committed
// once per step after the stepper's iteration has converged.
//
// Design note -- one break:
//  The wedge that breaks off a zone is the intact ice within the icebreaking
//  radius of the contact: D = convex hull of the disks (first contact node,
//  Rf) and (last contact node, Rl) -- the union of the disks centred along
//  the contact chord with R varying linearly from Rf to Rl (§4.4).  D's
//  boundary is a convex polygon with vertices at most Delta apart.  The new
//  edge is the boundary of (intact ice - D): walking the edge (ice on its
//  left), at each point where it enters D we follow D's boundary clockwise to
//  the next point where the edge leaves D, and go on from there (a local
//  Weiler-Atherton clip).  Ice cut off between two such crossings goes with
//  the wedge.  The walk covers every edge segment that the broadphase finds
//  overlapping D; a segment it cannot reach within the walk limit (another
//  part of the channel, far along the edge) is left alone and counted in
//  CommitStats::far_conflicts.
//
//  Crushed ice that the hull no longer presses (relative normal velocity
//  <= 0 at the node) is cleared: the node moves onto the waterline, just
//  outside it (MODEL.md §4.9 Decision: crushed ice does not accumulate, and
//  never reappears behind the ship).
#pragma once

#include "levelice/ice/icebreaking.hpp"

#include <vector>

namespace levelice {

/// One bending failure.
struct BreakEvent {
  double time = 0;                 ///< s
  Vec2 centre_E{0, 0};             ///< midpoint of the contact chord, E
  double radius_first = 0, radius_last = 0;  ///< Rf, Rl, m
  double opening_angle = 0;        ///< theta, rad
  double vertical_force = 0;       ///< FV at failure, N
  double failure_load = 0;         ///< Pf, N
  double area = 0;                 ///< ice area removed, m^2
  std::size_t zone_nodes = 0;      ///< ice nodes in contact in the zone
  std::vector<Vec2> piece_E;       ///< outline of the removed ice (closed polygon), E
};

struct CommitStats {
  std::size_t breaks = 0;
  std::size_t cleared_nodes = 0;   ///< crushed-ice nodes moved onto the waterline
  std::size_t far_conflicts = 0;   ///< see the design note
  double area_removed = 0;         ///< m^2
};

/// The memos of the evaluations, for commit_step's hull tests of the same
/// nodes (each may be null): a speed-up only, the same answers.
struct CommitMemos {
  ContactCache* contacts = nullptr;   ///< its per-node contains memos
  LoadsMemo* loads = nullptr;         ///< its per-node nearest-segment memos
};

/// Commits one step: breaks every zone whose FV >= Pf (loads from
/// evaluate_icebreaking at the same pose and velocity), then clears crushed
/// ice.  Appends the breaks to `events` (if given).
CommitStats commit_step(IceEdge& edge, const Hull& hull,
                        const ContactSet& contacts, const IceLoads& loads, const Pose2& pose,
                        const Twist2& nu, double time, std::vector<BreakEvent>* events,
                        const Vec2& ice_velocity_E = Vec2::Zero(), const CommitMemos& memos = {});

/// Removes the wedge D(first, Rf, last, Rl) from the ice (the break of one
/// zone; exposed for tests).  `start` is a live edge node inside D.
/// Returns the area removed (m^2) and fills `piece` with its outline.
double remove_wedge(IceEdge& edge, IceEdge::NodeId start, const Vec2& first, double radius_first,
                    const Vec2& last, double radius_last, std::vector<Vec2>* piece,
                    std::size_t* far_conflicts = nullptr);

/// The wedge polygon D (convex, counter-clockwise, vertices <= spacing apart).
std::vector<Vec2> wedge_polygon(const Vec2& first, double radius_first, const Vec2& last,
                                double radius_last, double spacing);

/// Moves crushed-ice nodes that the hull no longer presses onto the waterline.
std::size_t clear_crushed_ice(IceEdge& edge, const Hull& hull, const ContactSet& contacts,
                              const Pose2& pose, const Twist2& nu, const Vec2& ice_velocity_E,
                              const CommitMemos& memos = {});

}  // namespace levelice
