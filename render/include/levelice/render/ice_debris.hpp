// The broken ice pieces as the renderer shows them: a VISUAL model, not part
// of the simulation (the paper's model removes a wedge and forgets it; the
// forces on the ship do not depend on anything here).
//
// Each BreakEvent's outline becomes a slab of the sheet's thickness, at the
// place it broke from.  Then, stepped at a fixed visual time step (so that a
// frame at time t looks the same whatever the frame rate or the first frame):
//  - while the hull's waterline (plus a contact radius) overlaps the piece's
//    centre, the piece is pressed down and turned to lie against the hull
//    surface (tilted by the local slope angle phi about the waterline
//    tangent), held against that surface at its depth (inward of the
//    waterline by depth / tan(phi) on a sloped bow), and takes the hull's
//    normal velocity and a little of its tangential one (friction): it
//    slides along the hull as the ship passes it, until the waterline draws
//    in aft and the hull recedes from it (normal speed below
//    -release_normal_speed);
//  - once free it is given a push into the channel (away from the hull side
//    it last touched), floats back up, turns back flat, and drifts with its
//    velocity decaying (time constant drift_decay), spinning slowly down;
//  - behind the stern, in the propeller wash (wash_length astern, within the
//    beam), a free piece's velocity is drawn towards the wash's: astern at
//    up to wash_speed, and across the channel at up to wash_spread to a side
//    chosen per piece (a hash of its index), both fading with distance
//    astern, so that the broken ice spreads over the channel;
//  - pieces do not overlap: after each step, pieces whose outlines (turned
//    by their yaw, convex outlines by the separating-axis test) overlap
//    are pushed apart along the axis of least overlap, each half the
//    overlap (a sleeping piece does not move: the other takes it all), and
//    lose their closing velocity along it; pieces far apart in height
//    (one pressed under the other) pass;
//  - far behind the ship and at rest it sleeps (is no longer stepped).
//  - a free piece stays in the channel: the model keeps the ship's poses
//    every 2 m, and a piece whose centre has left the hull's footprint at
//    every one of the eleven poses nearest it (the channel the hull cut
//    there) by more than channel_margin is put back on that footprint's edge
//    and loses its velocity out of it (the walls' cusps are not modelled).
#pragma once

#include "levelice/engine/simulation.hpp"
#include "levelice/ice/breaking.hpp"
#include "levelice/render/mesh.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <vector>

namespace levelice::render {

struct DebrisOptions {
  double visual_dt = 0.05;        ///< s, fixed step of the visual model
  double outline_tolerance = 0.12;///< m, Douglas-Peucker tolerance of a piece outline
  std::size_t max_outline = 12;   ///< vertices per piece outline at most
  double contact_radius = 0.6;    ///< m, added to the hull outline for contact
  double friction = 0.25;         ///< share of the hull's tangential velocity a piece takes
  double turn_time = 0.35;        ///< s, time constant of turning to the hull surface
  double float_time = 2.0;        ///< s, time constant of floating back up and flat
  double drift_decay = 8.0;       ///< s, time constant of the drift velocity
  double max_depth_fraction = 0.7;///< of the draught: deepest a piece is pressed
  double release_speed = 0.5;     ///< m/s into the channel when the hull lets a piece go
  double release_normal_speed = 0.1; ///< m/s: the hull lets go where it recedes faster than this
  double wash_length = 70;        ///< m astern of the stern the propeller wash reaches
  double wash_speed = 1.2;        ///< m/s astern, at the stern
  double wash_spread = 0.9;       ///< m/s across the channel, at the stern
  double wash_time = 1.0;         ///< s, time constant of taking the wash's velocity
  bool collide = true;            ///< keep pieces from overlapping one another
  bool keep_in_channel = true;    ///< free pieces stay within the hull's swept footprint
};

/// One piece's outline and mesh in its own frame (centroid at the origin,
/// z from -h/2 to +h/2, top face up).  The mesh holds the top faces first,
/// then the sides, then the bottom faces (a renderer may draw a prefix).
struct PieceShape {
  std::vector<Vec2> outline;      ///< simplified, counter-clockwise
  double radius = 0;              ///< of the circle about the centroid holding it, m
  Mesh mesh;
  std::size_t top_vertices = 0, bottom_vertices = 0;
  /// The top alone from the outline cut to at most 4 vertices (two
  /// triangles instead of up to ten), for a piece so far off that the
  /// difference is under a pixel: `coarse_error` (m) is how far the outline's
  /// vertices lie from the coarse one.
  Mesh coarse_top;
  double coarse_error = 0;
};

struct Piece {
  std::uint32_t shape = 0;        ///< index into IceDebris::shapes()
  double born = 0;                ///< s
  Vec2 centre_E{0, 0};            ///< m
  double z = 0;                   ///< centre height (floating: freeboard - h/2), m
  double yaw = 0;                 ///< rad, about z
  Eigen::Quaterniond tilt = Eigen::Quaterniond::Identity();  ///< applied before yaw
  Vec2 velocity_E{0, 0};          ///< m/s
  Vec2 release_E{0, 0};           ///< into the channel from the hull side last touched (unit)
  double spin = 0;                ///< rad/s
  bool in_contact = false;
  bool asleep = false;
  std::uint32_t near_pose = 0;    ///< index of the recorded ship pose last found nearest
  /// Orientation piece frame -> E.
  Eigen::Matrix3d rotation() const;
};

class IceDebris {
 public:
  /// `thickness`, `freeboard`: of the ice sheet (m); `draught`: of the ship.
  IceDebris(double thickness, double freeboard, double draught, DebrisOptions opt = {});

  /// Adds the pieces of `breaks` (outlines in E) at their places.
  void add(std::span<const BreakEvent> breaks);
  /// Steps the visual model to time `t` (whole visual steps), the ship at
  /// `pose` moving with `nu`; the hull pushes the pieces.
  void advance_to(double t, const Hull& hull, const Pose2& pose, const Twist2& nu);

  const std::vector<Piece>& pieces() const { return pieces_; }
  const std::vector<PieceShape>& shapes() const { return shapes_; }
  double time() const { return time_; }
  std::size_t awake() const;

 private:
  void step(double h, const Hull& hull, const Pose2& pose, const Twist2& nu);
  void separate();
  void keep_in_channel(Piece& p, const PieceShape& s, const Hull& hull) const;

  double thickness_, freeboard_, draught_;
  DebrisOptions opt_;
  std::vector<PieceShape> shapes_;
  std::vector<Piece> pieces_;
  std::vector<std::uint32_t> awake_;   // indices of pieces still stepped
  std::vector<Pose2> poses_;           // the ship's poses, 2 m apart
  double time_ = 0;
  long steps_ = 0;
};

/// Freeboard of floating ice (m): h (1 - rho_i / rho_w).
double ice_freeboard(const IceProperties& ice, const WaterProperties& water);

}  // namespace levelice::render
