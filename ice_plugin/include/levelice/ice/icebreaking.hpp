// Continuous icebreaking (paper Section 2, MODEL.md §4): contact detection
// and force evaluation, pure functions of (hull pose, hull velocity, ice
// edge).  Nothing here changes the ice: the stepper calls them several times
// per step (the iteration of Eq. 35); bending failures and the edge update
// are committed once per step by commit_step() (breaking.hpp).
//
// Design note -- one evaluation:
//  1. find_contacts: the ice edge's broadphase gives the segments near the
//     hull's box; every node strictly inside the hull polygon is in contact;
//     a contact zone is a run of consecutive nodes inside (§4.1).  Its
//     contact path (in B) is: where the edge enters the hull, the nodes
//     inside, where it leaves.
//  2. evaluate_icebreaking, per zone:
//     - the depth profile of the path below each hull segment (the hull's
//       inside is split between segments by the node bisectors, so a sharp
//       stem is treated symmetrically, MODEL.md §10.5);
//     - contact area on the sloped hull, A = int min(d/cos phi, h/sin phi) ds
//       over the segment; for a triangular profile with depth Lc and base Lh
//       this is exactly Eq. 3 (Lc tan phi <= h) and Eq. 4 (otherwise); on
//       near-vertical hull the full thickness is reached over a ramp depth
//       instead (MODEL.md section 12, decision 21);
//     - crushing Fcr = sigma_c A (Eq. 5), normal to the hull surface;
//     - friction mu Fcr split by the relative velocity (Eq. 6-7);
//     - FH, FV (Eq. 8-9); horizontal force on the hull -FH n - fH t;
//     - icebreaking radius at the first and last contact nodes (Eq. 1-2),
//       opening angle theta at the zone centre (§4.4 Decision), bending
//       failure load Pf (Eq. 10).  The zone breaks when its FV >= Pf.
//  3. resultants F1brk, F2brk in B and F6brk about B's origin (§4.10).
#pragma once

#include "levelice/ice/geometry.hpp"
#include "levelice/ice/hull.hpp"
#include "levelice/ice/ice_edge.hpp"
#include "levelice/ice/properties.hpp"

#include <vector>

namespace levelice {

/// A run of consecutive ice nodes inside the hull.
struct ContactZone {
  std::vector<IceEdge::NodeId> nodes;   ///< in edge order
  /// contact path in B: entry point on the waterline, nodes, exit point
  std::vector<Vec2> path_B;
};

struct ContactSet {
  std::vector<ContactZone> zones;
  /// work done: segments the broadphase returned (nodes tested, when found
  /// through a ContactCache)
  std::size_t candidates = 0;
  std::size_t nodes_in_contact() const {
    std::size_t n = 0;
    for (const auto& z : zones) n += z.nodes.size();
    return n;
  }
};

/// Scratch buffers reused between calls (no allocation in the step loop).
struct ContactScratch {
  std::vector<IceEdge::NodeId> segments;
  std::vector<IceEdge::NodeId> inside;
};

/// MODEL.md §4.1.  `pose` places the hull in E.
ContactSet find_contacts(const IceEdge& edge, const Hull& hull, const Pose2& pose,
                         ContactScratch* scratch = nullptr);

/// The ice nodes near the hull, kept between searches so that the
/// stepper's many evaluations at nearby poses test only the few nodes that
/// can be inside the hull, instead of querying the broadphase and testing
/// every node in the hull's box each time.
///
/// Design note.  A rebuild at pose P0 queries the broadphase with the hull's
/// box inflated by the margin M and keeps every node within M of the hull
/// (in the body frame at P0), with d = its distance to the waterline,
/// sorted by d, and which side it is on.  At a later pose P a node's
/// body-frame position has moved by at most  delta = |x - x0| + |psi - psi0| (rho + |x - x0|)
/// (rho = hull radius + M bounds its distance from the ship's origin), so a
/// node farther than delta from the hull at P0 cannot be inside at P, and a
/// node not kept (farther than M) cannot either while delta < M; a node
/// inside deeper than delta is still inside.  A search tests the kept nodes
/// with d <= delta.  Nodes edited since the rebuild (read from the edge's
/// edit log) are classified the same way, at the rebuild's pose, and their
/// older entries dropped; a search rebuilds once delta reaches 9M/10 or stale
/// entries pile up.  Both bounds carry a 1e-6 m allowance for
/// rounding, so the contact set is exactly find_contacts' (same nodes,
/// same zones in the same order, same paths).
class ContactCache {
 public:
  explicit ContactCache(double margin_m = 0.4) : margin_(margin_m) {}
  /// Reads the edge's edit log up to now and classifies the edited nodes
  /// (cheap; searches do it too).
  void follow(const IceEdge& edge, const Hull& hull);
  void reset() { valid_ = false; sorted_edge_ = 0; last_ok_ = false; }
  long rebuilds() const { return rebuilds_; }
  long tested() const { return tested_; }   ///< nodes tested against the hull, in all
  long reordered() const { return reordered_; }   ///< searches that took the last one's key order
  long repeated() const { return repeated_; }     ///< searches that took the last one's nodes, untested
  /// Node id's memo of its last Hull::contains test (null: none yet), for
  /// other tests of the same node (Hull::contains(p, memo) answers as
  /// Hull::contains(p): a speed-up only).
  Hull::ContainsMemo* contains_memo(IceEdge::NodeId id) {
    return id < contains_.size() ? &contains_[id] : nullptr;
  }

 private:
  friend void find_contacts(const IceEdge&, const Hull&, const Pose2&, ContactCache&, ContactSet&);
  void rebuild(const IceEdge& edge, const Hull& hull, const Pose2& pose);
  double bound(const Pose2& pose) const;
  // how far a point within rho of the origin moves in B between poses a and b
  // (at most: the translation, and the turn over rho plus the translation)
  static double moved(const Pose2& a, const Pose2& b, double rho);
  // distance to the waterline and side at the rebuild's pose; false: farther out than M
  bool classify(const IceEdge& edge, const Hull& hull, IceEdge::NodeId id, double& d, bool& in) const;
  // classify past the box and the grid, at body position p
  bool classify_near(const Hull& hull, const Vec2& p, double& d, bool& in) const;
  void sort_near();   // near_ by (d, id)
  struct Entry { double d; IceEdge::NodeId id; std::uint32_t gen; };
  double margin_, rho_ = 0;
  bool valid_ = false;
  Pose2 ref_;
  PoseFrame ref_frame_;
  std::vector<Entry> near_;     // outside (or on the waterline) at the rebuild, sorted by d
  std::vector<Entry> added_;    // the same for nodes edited since, sorted by d
  std::vector<Entry> inner_;    // inside, farther than 4e-6 m from the waterline
  std::vector<std::uint32_t> gen_;     // per node id: entries of an older generation are stale
  std::vector<std::uint32_t> visit_;   // per node id: last pass that looked at it
  std::uint32_t visit_stamp_ = 0;
  std::vector<std::uint32_t> in_stamp_;  // per node id: == in_count_ when inside now
  std::vector<Hull::ContainsMemo> contains_;   // per node id: its last test (a speed-up only)
  std::uint32_t in_count_ = 0;
  // the last search's inside nodes in key order (in_stamp_ marks them), and
  // the edge's state they were sorted in (IceEdge::uid, edit_count; edge 0:
  // none): a search that finds the same nodes in the same edge takes this
  // order instead of sorting again (a node's key changes only by an edit)
  std::vector<IceEdge::NodeId> sorted_;
  std::uint64_t sorted_edge_ = 0, sorted_edits_ = 0;
  std::uint64_t seen_ = 0;             // edits read from the edge's log
  std::size_t stale_ = 0;              // stale entries in the lists
  std::vector<IceEdge::NodeId> segments_, inside_, edited_;
  std::vector<Entry> sort_buf_;        // sort_near's scratch
  long rebuilds_ = 0, tested_ = 0, reordered_ = 0, repeated_ = 0;
  // The last search, for a repeat at a pose that moved less than the
  // search's slack: how far every node could move and keep its answer (the
  // tested ones by their memos, the others by the bound), with the edge's
  // state and the rebuilds then.  A repeat in the same edge, without a
  // rebuild, whose move is less finds the same inside nodes.
  bool last_ok_ = false;
  Pose2 last_pose_;
  double last_slack_ = 0;
  std::uint64_t last_edge_ = 0, last_edits_ = 0, last_hull_ = 0;
  long last_rebuilds_ = -1;
  void grow(std::size_t pool);
  std::uint32_t next_visit();
};

/// find_contacts through a cache (same result; see ContactCache).
ContactSet find_contacts(const IceEdge& edge, const Hull& hull, const Pose2& pose,
                         ContactCache& cache);
/// Same, into `out` (its buffers are reused: no allocation once warm).
void find_contacts(const IceEdge& edge, const Hull& hull, const Pose2& pose, ContactCache& cache,
                   ContactSet& out);

/// The hull's box in E at `pose`.
Box2 hull_box_earth(const Hull& hull, const Pose2& pose);

/// Load of one zone on one hull segment.
struct SegmentLoad {
  std::size_t segment = 0;   ///< hull segment index
  double area = 0;           ///< Ac on the sloped hull, m^2
  double depth = 0;          ///< largest horizontal penetration Lc, m
  double length = 0;         ///< length of the hull segment in contact Lh, m
  Vec2 point_B{0, 0};        ///< where the load acts (on the waterline), B
  double vn = 0, vt = 0;     ///< relative velocity, normal (into ice) and tangential, m/s
  double crushing = 0;       ///< Fcr, N (Eq. 5)
  double friction_h = 0;     ///< fH, N (Eq. 6), signed along +t of the relative velocity
  double friction_v = 0;     ///< fV, N (Eq. 7)
  double horizontal = 0;     ///< FH, N (Eq. 8)
  double vertical = 0;       ///< FV, N (Eq. 9), on the ice, downwards
  Vec2 force_B{0, 0};        ///< horizontal force on the hull, N, in B
};

/// Loads and bending check of one zone.
struct ZoneLoad {
  std::vector<SegmentLoad> segments;
  double area = 0;            ///< m^2
  double crushing = 0;        ///< sum Fcr, N
  double vertical = 0;        ///< sum FV, N
  Vec2 force_B{0, 0};         ///< N
  double moment = 0;          ///< about B's origin, N m
  double radius_first = 0;    ///< Rf, m (Eq. 1 at the first contact node)
  double radius_last = 0;     ///< Rl, m
  double opening_angle = 0;   ///< theta, rad (in front of the contact, before clamping)
  double radius_factor = 1;   ///< the wedge's random radius factor (1 in uniform ice)
  double thickness = 0;       ///< local ice thickness at the zone, m
  double failure_load = 0;    ///< Pf, N (Eq. 10)
  Vec2 first_E{0, 0}, last_E{0, 0};  ///< first and last contact nodes, E
  bool breaks() const { return vertical >= failure_load && failure_load > 0; }
  double break_ratio() const { return failure_load > 0 ? vertical / failure_load : 0; }
};

struct IceLoads {
  Vec3 tau = Vec3::Zero();      ///< (F1brk, F2brk, F6brk) in B
  std::vector<ZoneLoad> zones;  ///< same order as ContactSet::zones
  double area = 0;              ///< total contact area, m^2
  /// max over zones of FV / Pf (>= 1: something breaks)
  double max_break_ratio() const {
    double m = 0;
    for (const auto& z : zones) m = std::max(m, z.break_ratio());
    return m;
  }
};

/// Everything evaluation needs that does not change during a run.
struct IceModel {
  IceProperties ice;       ///< the means (ice.variability says how they vary)
  WaterProperties water;
  double char_length = 0;  ///< l of Eq. 2 at the mean thickness, m (computed by make())
  /// The realisation of ice.variability drawn from `seed` (uniform by default).
  IceConditions conditions;
  static IceModel make(const IceProperties& ice, const WaterProperties& water,
                       std::uint64_t seed = 0);
};

/// Nearest-segment memos kept from one evaluation to the next (a speed-up
/// only: the loads are the same with or without, Hull::NearestMemo): one per
/// ice node id, and two per zone for the waterline crossings.
/// And per zone, the walks of the opening angle's chords (chord_ends): for
/// the edge's state (uid, edit count) and centre node, the node each walk
/// ended at, the largest squared distance of the nodes it passed and the
/// squared distance of the end node.  A walk at another radius r ends at
/// the same node when every node passed is nearer than r and the end node
/// (if the walk stopped there by distance) is not; then the chords are the
/// same and so is the width of the sector between them (kept too).
struct LoadsMemo {
  std::vector<Hull::NearestMemo> nodes, ends;
  struct Walk {
    IceEdge::NodeId end = IceEdge::kNone;
    double passed = 0, at = 0;   // squared distances, m^2
    bool by_radius = false;
  };
  struct Chords {
    std::uint64_t edge = 0, edits = 0;   // IceEdge::uid(), edit_count() (edge 0: empty)
    IceEdge::NodeId centre = IceEdge::kNone;
    std::size_t max_nodes = 0;
    Walk walk[2];                        // backwards, forwards
    // the width of the sector between the chords to the walks' ends (set
    // by evaluate_icebreaking; walking again unsets it)
    double width = 0;
    bool has_width = false;
  };
  std::vector<Chords> chords;
};

/// MODEL.md §4.2-4.10 for every zone.  `nu` is the ship's velocity in B;
/// `ice_velocity_E` the ice drift (m/s, E; zero for still ice).
IceLoads evaluate_icebreaking(const IceModel& model, const Hull& hull, const IceEdge& edge,
                              const ContactSet& contacts, const Pose2& pose, const Twist2& nu,
                              const Vec2& ice_velocity_E = Vec2::Zero());
/// Same, into `out` (its buffers are reused: no allocation once warm).
void evaluate_icebreaking(const IceModel& model, const Hull& hull, const IceEdge& edge,
                          const ContactSet& contacts, const Pose2& pose, const Twist2& nu,
                          const Vec2& ice_velocity_E, IceLoads& out);
/// Same, through `memo` (may be null).
void evaluate_icebreaking(const IceModel& model, const Hull& hull, const IceEdge& edge,
                          const ContactSet& contacts, const Pose2& pose, const Twist2& nu,
                          const Vec2& ice_velocity_E, IceLoads& out, LoadsMemo* memo);

/// Eq. 3-4 as printed: contact area of a triangular penetration of depth Lc
/// over a hull segment of length Lh with slope phi, ice thickness h.
double contact_area_triangle(double lc, double lh, double phi, double h);

/// Exact integral of (h/sin phi) min(d/d*, 1), d* = max(h cot phi, ramp),
/// over a piece of length `len` along which the depth d varies linearly
/// from d0 to d1 (m^2).  With ramp <= h cot phi this is
/// min(d/cos phi, h/sin phi), Eq. 3-4; `ramp` (IceProperties::
/// min_ramp_depth) keeps a (near-)vertical hull's area continuous in d.
double contact_area_linear(double d0, double d1, double len, double phi, double h,
                           double ramp = 0);

/// Opening angle of intact ice (rad, in [0, 2 pi)) at node `centre` between the
/// chords to the first edge points at distance >= radius on either side
/// (MODEL.md §4.4 Decision).  Walks at most `max_nodes` each way.
double opening_angle(const IceEdge& edge, IceEdge::NodeId centre, double radius,
                     std::size_t max_nodes = 100000);

/// The part of the intact-ice sector that lies in front of the contact
/// (MODEL.md section 12, decision 22), rad, in [0, pi]: the sector of
/// opening_angle(edge, centre, radius) -- from the forward chord
/// counter-clockwise to the backward chord -- intersected with the half-plane
/// of directions within 90 deg of `front_E` (the hull's outward normal at the
/// zone, pointing into the ice).  A straight edge pushed head-on gives pi; a
/// cusp less; an edge that crushed-ice clearing wrapped around the hull
/// (chords running back along the hull) no more than pi.
double opening_angle_in_front(const IceEdge& edge, IceEdge::NodeId centre, double radius,
                              const Vec2& front_E, std::size_t max_nodes = 100000);
/// The same on two chords from the contact point: `forward` and `backward`
/// (the chords to the edge after and before the centre node), rad.
double sector_in_front(const Vec2& forward, const Vec2& backward, const Vec2& front);

}  // namespace levelice
