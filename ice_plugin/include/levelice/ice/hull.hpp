// The hull waterline (MODEL.md §3): a closed, simple, counter-clockwise
// polygon of nodes in the body frame B, each node carrying the hull slope
// angle phi (angle between the hull surface and the horizontal plane,
// measured in the vertical plane normal to the waterline; (0, 90] deg).
//
// A Hull is immutable once made: make() validates and precomputes each
// segment's length, unit tangent t (counter-clockwise), outward unit normal
// n = (t.y, -t.x), slope (mean of its end nodes) and the unit bisectors at
// the nodes that split the polygon's inside into nearest-segment regions
// (used to treat a sharp stem symmetrically, MODEL.md §10.5).
#pragma once

#include "levelice/ice/geometry.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace levelice {

struct HullSegment {
  Vec2 a, b;          ///< end points in B, m
  Vec2 t;             ///< unit tangent a -> b
  Vec2 n;             ///< outward unit normal (into the water/ice)
  double length;      ///< m
  double slope;       ///< phi, rad
  double sin_phi, cos_phi, tan_phi;
};

class Hull {
 public:
  /// Validates and builds the hull.  `points` must close (last == first
  /// within 1e-9 m; the duplicate is dropped), have at least 3 distinct
  /// nodes, run counter-clockwise, not self-intersect, and `slopes_rad`
  /// (one per point, the closing duplicate included) must lie in (0, pi/2].
  /// Throws InputError(where, key, ...) naming `key` (e.g. "hull.waterline").
  static Hull make(const std::vector<Vec2>& points, const std::vector<double>& slopes_rad,
                   const std::string& where, const std::string& key = "hull.waterline");

  std::size_t size() const { return nodes_.size(); }
  const Vec2& node(std::size_t i) const { return nodes_[i]; }
  double node_slope(std::size_t i) const { return slopes_[i]; }
  const HullSegment& segment(std::size_t j) const { return segments_[j]; }
  const std::vector<HullSegment>& segments() const { return segments_; }
  /// inward unit bisector at node i (between segment i-1 and segment i)
  const Vec2& bisector(std::size_t i) const { return bisectors_[i]; }

  /// Strictly inside.  A point within 1e-9 m of the boundary is outside: it
  /// touches the hull but does not penetrate it (zero depth, zero area).
  bool contains(const Vec2& p_B) const;
  /// Index of the segment nearest to p_B and the distance to it (m).
  std::size_t nearest_segment(const Vec2& p_B, double* distance = nullptr) const;
  /// Nearest point on the boundary.
  Vec2 closest_boundary_point(const Vec2& p_B) const;

  const Box2& bounds() const { return bounds_; }   ///< in B
  double x_min() const { return bounds_.lo.x(); }
  double x_max() const { return bounds_.hi.x(); }
  double max_beam() const { return bounds_.hi.y() - bounds_.lo.y(); }
  double area() const { return area_; }            ///< waterplane area, m^2
  /// radius of the circle about B's origin that holds the hull, m
  double radius() const { return radius_; }

 private:
  std::vector<Vec2> nodes_;
  std::vector<double> slopes_;
  std::vector<HullSegment> segments_;
  std::vector<Vec2> bisectors_;
  // y-bands of the bounding box, each listing the segments that overlap it:
  // a point's inside test needs only the segments of its band
  std::vector<std::vector<std::uint32_t>> bands_;
  double band_y0_ = 0, band_h_ = 1;
  Box2 bounds_;
  double area_ = 0, radius_ = 0;
};

}  // namespace levelice
