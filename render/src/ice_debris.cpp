// The visual model of broken ice pieces; see ice_debris.hpp.
#include "levelice/render/ice_debris.hpp"

#include <algorithm>
#include <cmath>

namespace levelice::render {

namespace {

using V3 = Eigen::Vector3d;

const Rgba kPieceTop{236, 242, 246, 255};
const Rgba kPieceSide{150, 196, 212, 255};
const Rgba kPieceBottom{112, 160, 182, 255};

// top faces, then the sides, then the bottom faces (PieceShape's layout)
Mesh slab_mesh(const std::vector<Vec2>& outline, double h, std::size_t* top_vertices,
               std::size_t* bottom_vertices) {
  Mesh m;
  const auto tris = triangulate(outline);
  const double top = h / 2, bot = -h / 2;
  for (const auto& t : tris) {
    const Vec2 &a = outline[t[0]], &b = outline[t[1]], &c = outline[t[2]];
    m.add_triangle(V3(a.x(), a.y(), top), V3(b.x(), b.y(), top), V3(c.x(), c.y(), top), kPieceTop);
  }
  *top_vertices = m.vertices.size();
  for (std::size_t i = 0, n = outline.size(); i < n; ++i) {
    const Vec2& a = outline[i];
    const Vec2& b = outline[(i + 1) % n];
    if ((b - a).norm() < 1e-6) continue;
    m.add_quad(V3(a.x(), a.y(), bot), V3(b.x(), b.y(), bot), V3(b.x(), b.y(), top),
               V3(a.x(), a.y(), top), kPieceSide);
  }
  const std::size_t before = m.vertices.size();
  for (const auto& t : tris) {
    const Vec2 &a = outline[t[0]], &b = outline[t[1]], &c = outline[t[2]];
    m.add_triangle(V3(a.x(), a.y(), bot), V3(c.x(), c.y(), bot), V3(b.x(), b.y(), bot), kPieceBottom);
  }
  *bottom_vertices = m.vertices.size() - before;
  return m;
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double u = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

// the far level of detail of a shape's top (PieceShape::coarse_top)
void coarse_top(PieceShape& s, double h) {
  const std::vector<Vec2> c = simplify_closed(s.outline, 0.05, 4);
  double err = 0;
  for (const Vec2& p : s.outline) {
    double d = 1e300;
    for (std::size_t i = 0, n = c.size(); i < n; ++i) d = std::min(d, segment_distance(p, c[i], c[(i + 1) % n]));
    err = std::max(err, d);
  }
  s.coarse_error = err;
  for (const auto& t : triangulate(c)) {
    const Vec2 &a = c[t[0]], &b = c[t[1]], &e = c[t[2]];
    s.coarse_top.add_triangle(V3(a.x(), a.y(), h / 2), V3(b.x(), b.y(), h / 2), V3(e.x(), e.y(), h / 2), kPieceTop);
  }
}

}  // namespace

double ice_freeboard(const IceProperties& ice, const WaterProperties& water) {
  return ice.thickness * std::max(0.0, 1.0 - ice.density / water.density);
}

Eigen::Matrix3d Piece::rotation() const {
  return Eigen::AngleAxisd(yaw, V3::UnitZ()).toRotationMatrix() * tilt.toRotationMatrix();
}

IceDebris::IceDebris(double thickness, double freeboard, double draught, DebrisOptions opt)
    : thickness_(thickness), freeboard_(freeboard), draught_(draught), opt_(opt) {}

std::size_t IceDebris::awake() const { return awake_.size(); }

void IceDebris::add(std::span<const BreakEvent> breaks) {
  for (const BreakEvent& b : breaks) {
    std::vector<Vec2> poly = b.piece_E;
    if (poly.size() > 1 && (poly.front() - poly.back()).norm() < 1e-9) poly.pop_back();
    if (poly.size() < 3) continue;
    // area centroid
    double a2 = 0;
    Vec2 c(0, 0);
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
      const double w = cross(poly[i], poly[(i + 1) % n]);
      a2 += w;
      c += w * (poly[i] + poly[(i + 1) % n]);
    }
    if (std::abs(a2) < 2 * 0.02) continue;   // a sliver below 0.02 m^2: not drawn
    c /= 3 * a2;
    for (Vec2& p : poly) p -= c;
    if (a2 < 0) std::reverse(poly.begin(), poly.end());
    PieceShape s;
    s.outline = simplify_closed(poly, opt_.outline_tolerance, opt_.max_outline);
    for (const Vec2& p : s.outline) s.radius = std::max(s.radius, p.norm());
    s.mesh = slab_mesh(s.outline, thickness_, &s.top_vertices, &s.bottom_vertices);
    coarse_top(s, thickness_);
    Piece piece;
    piece.shape = static_cast<std::uint32_t>(shapes_.size());
    piece.born = b.time;
    piece.centre_E = c;
    // a small height step per piece keeps overlapping pieces from z-fighting
    piece.z = freeboard_ - thickness_ / 2 + 0.004 * static_cast<double>(pieces_.size() % 5);
    shapes_.push_back(std::move(s));
    awake_.push_back(static_cast<std::uint32_t>(pieces_.size()));
    pieces_.push_back(piece);
  }
}

void IceDebris::advance_to(double t, const Hull& hull, const Pose2& pose, const Twist2& nu) {
  while (static_cast<double>(steps_ + 1) * opt_.visual_dt <= t + 1e-9) {
    step(opt_.visual_dt, hull, pose, nu);
    ++steps_;
    time_ = static_cast<double>(steps_) * opt_.visual_dt;
  }
}

void IceDebris::keep_in_channel(Piece& p, const PieceShape& s, const Hull& hull) const {
  if (poses_.empty()) return;
  // the recorded pose nearest the piece, walked to from the last one found
  std::size_t j = std::min<std::size_t>(p.near_pose, poses_.size() - 1);
  auto d2 = [&](std::size_t k) { return (poses_[k].position() - p.centre_E).squaredNorm(); };
  while (j + 1 < poses_.size() && d2(j + 1) < d2(j)) ++j;
  while (j > 0 && d2(j - 1) < d2(j)) --j;
  p.near_pose = static_cast<std::uint32_t>(j);
  const double margin = std::min(0.35 * s.radius, 0.2 * hull.max_beam());
  const std::size_t k0 = j >= 5 ? j - 5 : 0, k1 = std::min(poses_.size() - 1, j + 5);
  double best = 1e300;
  Vec2 fix = p.centre_E, out_E(0, 0);
  // the nearest pose first (most pieces are well inside it), then its neighbours
  for (std::size_t i = k0; i <= k1 + 1; ++i) {
    const std::size_t k = i == k0 ? j : i - 1;
    if (i > k0 && k == j) continue;
    const Vec2 q = poses_[k].to_body(p.centre_E);
    if (q.x() < hull.x_min() || q.x() > hull.x_max()) continue;   // off this footprint's ends: not a side wall
    double d = 0;
    const std::size_t seg = hull.nearest_segment(q, &d);
    if (hull.contains(q) && d >= margin) return;   // well inside one footprint
    const double outside = hull.contains(q) ? margin - d : margin + d;
    if (outside < best) {
      best = outside;
      const Vec2 n = hull.segment(seg).n;
      fix = poses_[k].to_earth(hull.closest_boundary_point(q) - margin * n);
      out_E = poses_[k].rotate_to_earth(n);
    }
  }
  if (best == 1e300) return;
  p.centre_E = fix;
  const double vo = p.velocity_E.dot(out_E);
  if (vo > 0) p.velocity_E -= vo * out_E;
}

void IceDebris::step(double h, const Hull& hull, const Pose2& pose, const Twist2& nu) {
  if (poses_.empty() || (poses_.back().position() - pose.position()).norm() >= 2.0) poses_.push_back(pose);
  const double turn = 1 - std::exp(-h / opt_.turn_time);
  const double rise = 1 - std::exp(-h / opt_.float_time);
  const double decay = std::exp(-h / opt_.drift_decay);
  const double spin_decay = std::exp(-h / 4.0);
  const Eigen::Quaterniond flat = Eigen::Quaterniond::Identity();
  std::vector<std::uint32_t> still_awake;
  still_awake.reserve(awake_.size());
  for (std::uint32_t idx : awake_) {
    Piece& p = pieces_[idx];
    const PieceShape& s = shapes_[p.shape];
    const double z_float = freeboard_ - thickness_ / 2 + 0.004 * static_cast<double>(idx % 5);
    const Vec2 q = pose.to_body(p.centre_E);
    const double reach = opt_.contact_radius + 0.35 * s.radius;
    bool contact = false;
    if (q.norm() < hull.radius() + reach + 1.0) {
      double d = 0;
      const std::size_t j = hull.nearest_segment(q, &d);
      const double signed_d = hull.contains(q) ? -d : d;
      const HullSegment& seg = hull.segment(j);
      // the hull holds a piece only where it moves into it: aft of the
      // midbody the waterline draws in and lets the pieces go
      const bool pressing = nu.point_velocity(q).dot(seg.n) > -opt_.release_normal_speed;
      if (signed_d < reach && pressing) {
        contact = true;
        const Vec2 cp = hull.closest_boundary_point(q);
        // against the hull surface at the piece's depth: a sloped side is
        // inward of the waterline there by depth / tan(phi)
        const double depth = std::max(0.0, -p.z);
        const double inward = seg.sin_phi > 1e-9 ? depth * seg.cos_phi / seg.sin_phi : 0.0;
        const Vec2 q_new = cp + (0.5 * thickness_ + 0.1 - inward) * seg.n;
        p.centre_E = pose.to_earth(q_new);
        const Vec2 n_E = pose.rotate_to_earth(seg.n), t_E = pose.rotate_to_earth(seg.t);
        const Vec2 v_hull = pose.rotate_to_earth(nu.point_velocity(q_new));
        p.velocity_E = std::max(v_hull.dot(n_E), 0.0) * n_E + opt_.friction * v_hull.dot(t_E) * t_E;
        p.spin = 0.5 * opt_.friction * v_hull.dot(t_E) / std::max(s.radius, 1.0);
        p.release_E = -n_E;
        // turn to lie against the hull: tilt by phi about the waterline tangent
        // (outer side up), pressed down so that it slides under the water
        const V3 axis_E(-t_E.x(), -t_E.y(), 0.0);
        const V3 axis = Eigen::AngleAxisd(-p.yaw, V3::UnitZ()) * axis_E;
        const Eigen::Quaterniond target(Eigen::AngleAxisd(seg.slope, axis.normalized()));
        p.tilt = p.tilt.slerp(turn, target).normalized();
        const double z_target =
            std::max(-opt_.max_depth_fraction * draught_, -0.8 * s.radius * seg.sin_phi - 0.3);
        p.z += (z_target - p.z) * turn;
      }
    }
    if (!contact && p.in_contact) {
      // just released behind the hull: it comes up into the channel, away
      // from the wall it was pressed against
      // (0.6 to 2 times release_speed, by a hash of the piece's index, so that
      // the pieces spread over the channel instead of lining its walls)
      std::uint32_t k = idx * 2654435761u;
      k ^= k >> 16;
      const double spread = 0.6 + 1.4 * static_cast<double>(k & 0xffffu) / 65535.0;
      p.velocity_E += spread * opt_.release_speed * p.release_E;
    }
    if (!contact && q.x() < hull.x_min() + 5.0 && q.x() > hull.x_min() - opt_.wash_length &&
        std::abs(q.y()) < 0.75 * hull.max_beam()) {
      // the propeller wash: astern and across the channel, fading astern
      const double fall = std::clamp(1.0 - (hull.x_min() - q.x()) / opt_.wash_length, 0.0, 1.0);
      std::uint32_t k = (idx + 0x9e3779b9u) * 2246822519u;
      k ^= k >> 15;
      const double side = 2.0 * static_cast<double>(k & 0xffffu) / 65535.0 - 1.0;   // in [-1, 1]
      const Vec2 target = pose.rotate_to_earth(Vec2(-opt_.wash_speed * fall, opt_.wash_spread * fall * side));
      p.velocity_E += (target - p.velocity_E) * (1 - std::exp(-h / opt_.wash_time));
    }
    if (!contact) {
      p.z += (z_float - p.z) * rise;
      p.tilt = p.tilt.slerp(rise, flat).normalized();
      p.velocity_E *= decay;
      p.centre_E += h * p.velocity_E;
      p.yaw += h * p.spin;
      p.spin *= spin_decay;
    }
    if (!contact && opt_.keep_in_channel) keep_in_channel(p, s, hull);
    p.in_contact = contact;
    const bool far = q.norm() > hull.radius() + 30.0;
    if (!contact && far && p.velocity_E.norm() < 0.02 && std::abs(p.z - z_float) < 0.01 &&
        p.tilt.angularDistance(flat) < 0.01) {
      p.z = z_float;
      p.tilt = flat;
      p.velocity_E.setZero();
      p.spin = 0;
      p.asleep = true;
    } else {
      still_awake.push_back(idx);
    }
  }
  awake_ = std::move(still_awake);
  if (opt_.collide) {
    separate();
    if (opt_.keep_in_channel)
      for (std::uint32_t idx : awake_)
        if (!pieces_[idx].in_contact) keep_in_channel(pieces_[idx], shapes_[pieces_[idx].shape], hull);
  }
}

namespace {

/// The outline of a piece in E's plane (turned by its yaw; the tilt is left out).
void world_outline(const Piece& p, const PieceShape& s, std::vector<Vec2>& out) {
  const double c = std::cos(p.yaw), sn = std::sin(p.yaw);
  out.clear();
  for (const Vec2& v : s.outline) out.push_back(p.centre_E + Vec2(c * v.x() - sn * v.y(), sn * v.x() + c * v.y()));
}

/// Separating-axis test of two convex outlines: false if they do not
/// overlap, else the unit axis (from a towards b) and the overlap along it.
bool overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b, const Vec2& ca, const Vec2& cb, Vec2* axis,
             double* depth) {
  double best = 1e300;
  Vec2 best_axis(1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<Vec2>& poly = pass == 0 ? a : b;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
      const Vec2 e = poly[(i + 1) % n] - poly[i];
      const double len = e.norm();
      if (len < 1e-9) continue;
      const Vec2 ax(e.y() / len, -e.x() / len);
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const Vec2& v : a) {
        const double d = v.dot(ax);
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const Vec2& v : b) {
        const double d = v.dot(ax);
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      const double o = std::min(amax - bmin, bmax - amin);
      if (o <= 0) return false;
      if (o < best) {
        best = o;
        best_axis = ax;
      }
    }
  }
  if ((cb - ca).dot(best_axis) < 0) best_axis = -best_axis;
  *axis = best_axis;
  *depth = best;
  return true;
}

}  // namespace

void IceDebris::separate() {
  if (awake_.empty()) return;
  // a grid over the awake pieces' neighbourhood: each piece in the cells its
  // bounding circle covers (cells of 4 m; keys sorted, so the order is fixed)
  const double cell = 4.0;
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (std::uint32_t i : awake_) {
    lo = lo.cwiseMin(pieces_[i].centre_E);
    hi = hi.cwiseMax(pieces_[i].centre_E);
  }
  lo -= Vec2(20, 20);
  hi += Vec2(20, 20);
  const long nx = static_cast<long>((hi.x() - lo.x()) / cell) + 1, ny = static_cast<long>((hi.y() - lo.y()) / cell) + 1;
  if (nx * ny > 4000000) return;   // pieces spread over kilometres awake: not worth it
  std::vector<std::pair<long, std::uint32_t>> entries;
  auto add = [&](std::uint32_t i) {
    const Piece& p = pieces_[i];
    const double r = shapes_[p.shape].radius;
    const long x0 = static_cast<long>((p.centre_E.x() - r - lo.x()) / cell), x1 = static_cast<long>((p.centre_E.x() + r - lo.x()) / cell);
    const long y0 = static_cast<long>((p.centre_E.y() - r - lo.y()) / cell), y1 = static_cast<long>((p.centre_E.y() + r - lo.y()) / cell);
    for (long y = std::max(0L, y0); y <= std::min(ny - 1, y1); ++y)
      for (long x = std::max(0L, x0); x <= std::min(nx - 1, x1); ++x) entries.push_back({y * nx + x, i});
  };
  for (std::uint32_t i = 0; i < pieces_.size(); ++i) {
    const Vec2& c = pieces_[i].centre_E;
    if (c.x() < lo.x() || c.y() < lo.y() || c.x() > hi.x() || c.y() > hi.y()) continue;
    add(i);
  }
  std::sort(entries.begin(), entries.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t a = 0; a < entries.size();) {
    std::size_t b = a;
    while (b < entries.size() && entries[b].first == entries[a].first) ++b;
    for (std::size_t i = a; i < b; ++i)
      for (std::size_t j = i + 1; j < b; ++j) {
        const std::uint32_t p = entries[i].second, q = entries[j].second;
        if (pieces_[p].asleep && pieces_[q].asleep) continue;
        pairs.push_back({std::min(p, q), std::max(p, q)});
      }
    a = b;
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<Vec2> pa, pb;
  for (const auto& [i, j] : pairs) {
    Piece& a = pieces_[i];
    Piece& b = pieces_[j];
    const double ra = shapes_[a.shape].radius, rb = shapes_[b.shape].radius;
    if ((a.centre_E - b.centre_E).squaredNorm() >= (ra + rb) * (ra + rb)) continue;
    if (std::abs(a.z - b.z) > thickness_) continue;   // one pressed under the other
    world_outline(a, shapes_[a.shape], pa);
    world_outline(b, shapes_[b.shape], pb);
    Vec2 axis;
    double depth = 0;
    if (!overlap(pa, pb, a.centre_E, b.centre_E, &axis, &depth)) continue;
    const double wa = a.asleep ? 0.0 : b.asleep ? 1.0 : 0.5;
    const double wb = 1.0 - wa;
    a.centre_E -= wa * depth * axis;
    b.centre_E += wb * depth * axis;
    // no closing velocity along the axis: both take the mean there
    const double va = a.velocity_E.dot(axis), vb = b.velocity_E.dot(axis);
    if (va > vb && !a.asleep && !b.asleep) {
      const double m = 0.5 * (va + vb);
      a.velocity_E += (m - va) * axis;
      b.velocity_E += (m - vb) * axis;
    }
  }
}

}  // namespace levelice::render
