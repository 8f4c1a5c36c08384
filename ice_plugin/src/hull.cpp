// Hull waterline polygon: validation and point queries (MODEL.md §3).
#include "levelice/ice/hull.hpp"

#include "levelice/error.hpp"
#include "levelice/validation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace levelice {
namespace {

constexpr double kBoundaryTol = 1e-9;  // m: closer than this to the waterline = on it

std::string point_str(const Vec2& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// proper or touching intersection of segments [a,b] and [c,d]
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on_seg = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on [p,q], collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return (d1 == 0 && on_seg(a, b, c)) || (d2 == 0 && on_seg(a, b, d)) ||
         (d3 == 0 && on_seg(c, d, a)) || (d4 == 0 && on_seg(c, d, b));
}

double segment_distance_sq(const HullSegment& s, const Vec2& p, double* along = nullptr) {
  const double t = std::clamp((p - s.a).dot(s.t), 0.0, s.length);
  if (along) *along = t;
  return (p - (s.a + t * s.t)).squaredNorm();
}

}  // namespace

Hull Hull::make(const std::vector<Vec2>& points, const std::vector<double>& slopes_rad,
                const std::string& where, const std::string& key) {
  require(points.size() <= kMaxNodes + 1, where, key,
          "has " + std::to_string(points.size()) + " rows: at most " + std::to_string(kMaxNodes) +
              " nodes (and the closing row) are allowed; a waterline needs a few hundred");
  require(points.size() == slopes_rad.size(), where, key,
          "needs one slope angle per node (" + std::to_string(points.size()) + " nodes, " +
              std::to_string(slopes_rad.size()) + " slopes)");
  for (std::size_t i = 0; i < points.size(); ++i)
    require(points[i].allFinite(), where, key, "node " + std::to_string(i) + " is not finite");
  require(points.size() >= 2 && (points.front() - points.back()).norm() <= 1e-9, where, key,
          "is not closed: the last node must repeat the first (first " +
              (points.empty() ? std::string("none") : point_str(points.front())) + ", last " +
              (points.empty() ? std::string("none") : point_str(points.back())) + ")");
  Hull h;
  h.nodes_.assign(points.begin(), points.end() - 1);
  h.slopes_.assign(slopes_rad.begin(), slopes_rad.end() - 1);
  const std::size_t n = h.nodes_.size();
  require(n >= 3, where, key,
          "needs at least 3 distinct nodes (got " + std::to_string(n) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = h.slopes_[i];
    require(std::isfinite(phi) && phi > 0 && phi <= std::numbers::pi / 2 + 1e-12, where, key,
            "slope angle of node " + std::to_string(i) + " must be in (0, 90] deg (got " +
                format_number(rad_to_deg(phi)) + ")");
    require((h.nodes_[(i + 1) % n] - h.nodes_[i]).norm() > 1e-9, where, key,
            "nodes " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                " coincide at " + point_str(h.nodes_[i]));
  }
  // simple polygon: no two non-adjacent segments touch
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;
      if (segments_intersect(h.nodes_[i], h.nodes_[(i + 1) % n], h.nodes_[j],
                             h.nodes_[(j + 1) % n]))
        throw InputError(where, key,
                         "intersects itself: segment " + std::to_string(i) + " " +
                             point_str(h.nodes_[i]) + "-" + point_str(h.nodes_[(i + 1) % n]) +
                             " crosses segment " + std::to_string(j) + " " +
                             point_str(h.nodes_[j]) + "-" + point_str(h.nodes_[(j + 1) % n]));
    }
  }
  // orientation: counter-clockwise = positive shoelace area
  double twice_area = 0;
  for (std::size_t i = 0; i < n; ++i) twice_area += cross(h.nodes_[i], h.nodes_[(i + 1) % n]);
  require(twice_area > 0, where, key,
          "must run counter-clockwise seen from above (x forward, y to port); this one runs "
          "clockwise");
  h.area_ = 0.5 * twice_area;
  h.segments_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    HullSegment& s = h.segments_[i];
    s.a = h.nodes_[i];
    s.b = h.nodes_[(i + 1) % n];
    s.length = (s.b - s.a).norm();
    s.t = (s.b - s.a) / s.length;
    s.n = Vec2(s.t.y(), -s.t.x());
    s.slope = 0.5 * (h.slopes_[i] + h.slopes_[(i + 1) % n]);
    s.sin_phi = std::sin(s.slope);
    s.cos_phi = std::cos(s.slope);
    s.tan_phi = std::tan(s.slope);
    h.bounds_.expand(s.a);
    h.radius_ = std::max(h.radius_, s.a.norm());
  }
  h.arc_start_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    h.arc_start_[i] = h.perimeter_;
    h.perimeter_ += h.segments_[i].length;
  }
  constexpr std::size_t kBands = 64;
  h.band_y0_ = h.bounds_.lo.y();
  h.band_h_ = (h.bounds_.hi.y() - h.bounds_.lo.y()) / kBands;
  h.bands_.assign(kBands, {});
  for (std::size_t j = 0; j < n; ++j) {
    const HullSegment& s = h.segments_[j];
    const double ylo = std::min(s.a.y(), s.b.y()) - 2 * kBoundaryTol;
    const double yhi = std::max(s.a.y(), s.b.y()) + 2 * kBoundaryTol;
    const long b0 = std::max(0L, static_cast<long>(std::floor((ylo - h.band_y0_) / h.band_h_)));
    const long b1 = std::min(static_cast<long>(kBands) - 1,
                             static_cast<long>(std::floor((yhi - h.band_y0_) / h.band_h_)));
    for (long b = b0; b <= b1; ++b) h.bands_[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(j));
  }
  h.bisectors_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 in0 = -h.segments_[(i + n - 1) % n].n, in1 = -h.segments_[i].n;
    Vec2 b = in0 + in1;
    h.bisectors_[i] = b.norm() > 1e-12 ? Vec2(b.normalized()) : Vec2(h.segments_[i].t);
  }
  h.build_grid();
  static std::atomic<std::uint64_t> next_uid{1};
  h.uid_ = next_uid.fetch_add(1, std::memory_order_relaxed);
  return h;
}

void Hull::build_grid() {
  // about 512 cells along the hull's larger side; a margin of 32 cells (at
  // least 2 m) around the box, where contact nodes come near
  const double size = std::max(bounds_.hi.x() - bounds_.lo.x(), bounds_.hi.y() - bounds_.lo.y());
  Grid g;
  // a hull smaller than 4 m across: at most about 1024 cells along the box
  // with its 2 m margins (the fuzzer's 0.01 m hull asked for 4e10 cells and
  // 2.3 GB); from 4 m on, size / 512 is the larger and is what it always was
  g.h = std::max(size / 512.0, (size + 4.0) / 1024.0);
  const double margin = std::max(2.0, 32 * g.h);
  g.x0 = bounds_.lo.x() - margin;
  g.y0 = bounds_.lo.y() - margin;
  constexpr long kBlock = 8;   // fine cells per coarse cell, each way
  g.nx = kBlock * static_cast<long>(std::ceil((bounds_.hi.x() + margin - g.x0) / (kBlock * g.h)));
  g.ny = kBlock * static_cast<long>(std::ceil((bounds_.hi.y() + margin - g.y0) / (kBlock * g.h)));
  const std::size_t cells = static_cast<std::size_t>(g.nx * g.ny);
  g.start.assign(cells + 1, 0);
  g.side.assign(cells, 0);
  g.dlo.assign(cells, 0.0f);
  g.dfar.assign(cells, 0.0f);
  g.tstart.assign(cells + 1, 0);

  // Candidates of a cell of half-diagonal r centred at c: a segment nearest
  // to some point p of the cell (|p - c| <= r) has
  //   d_j(c) - r <= d_j(p) = dmin(p) <= dmin(c) + r,
  // so the list {j : d_j(c) <= dmin(c) + 2 r} holds it (the slack covers
  // rounding).  A coarse level (kBlock x kBlock fine cells) is built from
  // all segments; a fine cell's nearest segments are nearest for points of
  // its coarse cell, so its list is built from the coarse cell's, exactly.
  const double hc = kBlock * g.h;
  const double rc = 0.5 * std::sqrt(2.0) * hc, r = 0.5 * std::sqrt(2.0) * g.h;
  const long ncx = g.nx / kBlock, ncy = g.ny / kBlock;
  std::vector<std::uint32_t> coarse;
  std::vector<double> d(segments_.size());
  for (long kc = 0; kc < ncy; ++kc) {
    for (long ic = 0; ic < ncx; ++ic) {
      const Vec2 cc(g.x0 + (static_cast<double>(ic) + 0.5) * hc, g.y0 + (static_cast<double>(kc) + 0.5) * hc);
      double dmin = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < segments_.size(); ++j) {
        d[j] = std::sqrt(segment_distance_sq(segments_[j], cc));
        dmin = std::min(dmin, d[j]);
      }
      coarse.clear();
      for (std::size_t j = 0; j < segments_.size(); ++j)
        if (d[j] <= dmin + 2 * rc + 1e-9) coarse.push_back(static_cast<std::uint32_t>(j));
      for (long kf = 0; kf < kBlock; ++kf) {
        for (long jf = 0; jf < kBlock; ++jf) {
          const long i = ic * kBlock + jf, k = kc * kBlock + kf;
          const std::size_t c = static_cast<std::size_t>(k * g.nx + i);
          const Vec2 centre(g.x0 + (static_cast<double>(i) + 0.5) * g.h,
                            g.y0 + (static_cast<double>(k) + 0.5) * g.h);
          double fmin = std::numeric_limits<double>::infinity();
          for (std::uint32_t j : coarse) {
            d[j] = std::sqrt(segment_distance_sq(segments_[j], centre));
            fmin = std::min(fmin, d[j]);
          }
          // the cell's list, filled in cell order below (CSR)
          for (std::uint32_t j : coarse)
            if (d[j] <= fmin + 2 * r + 1e-9) g.list.push_back(j);
          g.start[c + 1] = static_cast<std::uint32_t>(g.list.size());
          // the whole cell lies farther than 1e-6 m from the waterline: every
          // point of it is on the centre's side, far beyond the 1e-9 m tolerance
          if (fmin > r + 1e-6) g.side[c] = contains_scan(centre) ? 1 : 2;
          // every point of the cell is at least fmin - r from the waterline
          // (rounded down to a float, less a hair)
          const double lo = fmin - r - 1e-6;
          if (lo > 0) {
            float f = static_cast<float>(lo);
            if (static_cast<double>(f) > lo) f = std::nextafter(f, 0.0f);
            g.dlo[c] = f;
          }
          // a segment not in the cell's list is farther than this from
          // every point of the cell: one left out here has d_j(centre) >
          // fmin + 2 r (so d_j(p) > fmin + r), one left out of the coarse
          // list has d_j(coarse centre) > dmin + 2 rc (so d_j(p) > dmin + rc)
          const double far = std::min(fmin + r, dmin + rc) - 1e-6;
          if (far > 0) {
            float f = static_cast<float>(far);
            if (static_cast<double>(f) > far) f = std::nextafter(f, 0.0f);
            g.dfar[c] = f;
          }
        }
      }
    }
  }
  // the lists were appended coarse cell by coarse cell: reorder to cell order
  {
    std::vector<std::uint32_t> start(cells + 1, 0), list;
    list.reserve(g.list.size());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> range(cells);
    std::uint32_t at = 0;
    for (long kc = 0; kc < ncy; ++kc)
      for (long ic = 0; ic < ncx; ++ic)
        for (long kf = 0; kf < kBlock; ++kf)
          for (long jf = 0; jf < kBlock; ++jf) {
            const std::size_t c = static_cast<std::size_t>((kc * kBlock + kf) * g.nx + ic * kBlock + jf);
            // g.start[c + 1] holds the end of this cell's run, `at` its start
            range[c] = {at, g.start[c + 1]};
            at = g.start[c + 1];
          }
    for (std::size_t c = 0; c < cells; ++c) {
      list.insert(list.end(), g.list.begin() + range[c].first, g.list.begin() + range[c].second);
      start[c + 1] = static_cast<std::uint32_t>(list.size());
    }
    g.start = std::move(start);
    g.list = std::move(list);
  }
  // segments touching each cell (their box, inflated by 1e-6 m, overlaps it)
  std::vector<std::vector<std::uint32_t>> touch(cells);
  for (std::size_t j = 0; j < segments_.size(); ++j) {
    const HullSegment& sg = segments_[j];
    const long i0 = static_cast<long>(std::floor((std::min(sg.a.x(), sg.b.x()) - 1e-6 - g.x0) / g.h));
    const long i1 = static_cast<long>(std::floor((std::max(sg.a.x(), sg.b.x()) + 1e-6 - g.x0) / g.h));
    const long k0 = static_cast<long>(std::floor((std::min(sg.a.y(), sg.b.y()) - 1e-6 - g.y0) / g.h));
    const long k1 = static_cast<long>(std::floor((std::max(sg.a.y(), sg.b.y()) + 1e-6 - g.y0) / g.h));
    for (long k = std::max(0L, k0); k <= std::min(g.ny - 1, k1); ++k)
      for (long i = std::max(0L, i0); i <= std::min(g.nx - 1, i1); ++i)
        touch[static_cast<std::size_t>(k * g.nx + i)].push_back(static_cast<std::uint32_t>(j));
  }
  for (std::size_t c = 0; c < cells; ++c) {
    g.tlist.insert(g.tlist.end(), touch[c].begin(), touch[c].end());
    g.tstart[c + 1] = static_cast<std::uint32_t>(g.tlist.size());
  }
  // supporting segments (see hull.hpp), and for each cell near the
  // waterline the one of its list that the cell's centre lies farthest
  // beyond (none when no segment of the list supports the hull).  A segment
  // is taken when no node lies more than 1e-12 m per metre of the hull's
  // size beyond its line (a convex waterline: every segment; rounding puts
  // its neighbours' nodes a hair off the line); eta keeps the largest
  // excess, so the hull lies within eta of its inner side exactly.
  const double eta_limit = 1e-12 * (1.0 + radius_);
  support_eta_.assign(segments_.size(), -1.0);
  for (std::size_t j = 0; j < segments_.size(); ++j) {
    const HullSegment& sg = segments_[j];
    double eta = 0;
    for (const Vec2& x : nodes_) {
      eta = std::max(eta, (x - sg.a).dot(sg.n));
      if (eta > eta_limit) break;
    }
    if (eta <= eta_limit) support_eta_[j] = eta;
  }
  g.support.assign(cells, kNoSupport);
  for (std::size_t c = 0; c < cells; ++c) {
    if (g.side[c] != 0) continue;
    const long i = static_cast<long>(c) % g.nx, k = static_cast<long>(c) / g.nx;
    const Vec2 centre(g.x0 + (static_cast<double>(i) + 0.5) * g.h, g.y0 + (static_cast<double>(k) + 0.5) * g.h);
    double best = -std::numeric_limits<double>::infinity();
    for (std::uint32_t t = g.start[c]; t < g.start[c + 1]; ++t) {
      const std::uint32_t j = g.list[t];
      if (support_eta_[j] < 0) continue;
      const double e = (centre - segments_[j].a).dot(segments_[j].n) - support_eta_[j];
      if (e > best) { best = e; g.support[c] = j; }
    }
  }
  grid_ = std::move(g);
}

double Hull::last_crossing(const Vec2& p, const Vec2& q) const {
  // the hull segments that can meet p -> q touch the cells of its box
  // (inflated like the segments' boxes); far away from the grid, or for a
  // long p -> q, all segments are tested.  The largest t does not depend
  // on the order of the tests.
  const Vec2 d = q - p;
  auto test = [&](const HullSegment& s, double& best_t) {
    const Vec2 e = s.b - s.a;
    const double den = cross(d, e);
    if (std::abs(den) < 1e-300) return;
    const Vec2 w = s.a - p;
    const double t = cross(w, e) / den;   // along p -> q
    const double u = cross(w, d) / den;   // along the hull segment
    if (t >= 0 && t <= 1 && u >= 0 && u <= 1 && t > best_t) best_t = t;
  };
  double best_t = -1;
  const Grid& g = grid_;
  const double fx0 = (std::min(p.x(), q.x()) - 1e-6 - g.x0) / g.h;
  const double fx1 = (std::max(p.x(), q.x()) + 1e-6 - g.x0) / g.h;
  const double fy0 = (std::min(p.y(), q.y()) - 1e-6 - g.y0) / g.h;
  const double fy1 = (std::max(p.y(), q.y()) + 1e-6 - g.y0) / g.h;
  const bool in_grid = fx0 >= 0 && fy0 >= 0 && fx1 < static_cast<double>(g.nx) &&
                       fy1 < static_cast<double>(g.ny);
  const long i0 = in_grid ? static_cast<long>(fx0) : 0, i1 = in_grid ? static_cast<long>(fx1) : 0;
  const long k0 = in_grid ? static_cast<long>(fy0) : 0, k1 = in_grid ? static_cast<long>(fy1) : 0;
  if (!in_grid || (i1 - i0 + 1) * (k1 - k0 + 1) > 16) {
    for (const HullSegment& s : segments_) test(s, best_t);
    return best_t;
  }
  if (i0 == i1 && k0 == k1) {   // one cell: its list holds each segment once
    const std::size_t c = static_cast<std::size_t>(k0 * g.nx + i0);
    for (std::uint32_t t = g.tstart[c]; t < g.tstart[c + 1]; ++t) test(segments_[g.tlist[t]], best_t);
    return best_t;
  }
  std::uint32_t seen[64];
  std::size_t nseen = 0;
  for (long k = k0; k <= k1; ++k)
    for (long i = i0; i <= i1; ++i) {
      const std::size_t c = static_cast<std::size_t>(k * g.nx + i);
      for (std::uint32_t t = g.tstart[c]; t < g.tstart[c + 1]; ++t) {
        const std::uint32_t j = g.tlist[t];
        bool again = false;
        for (std::size_t m = 0; m < nseen && !again; ++m) again = seen[m] == j;
        if (again) continue;
        if (nseen < 64) seen[nseen++] = j;   // (a 65th is tested again: harmless)
        test(segments_[j], best_t);
      }
    }
  return best_t;
}

bool Hull::contains(const Vec2& p) const {
  if (p.x() <= bounds_.lo.x() || p.x() >= bounds_.hi.x() || p.y() <= bounds_.lo.y() ||
      p.y() >= bounds_.hi.y())
    return false;
  const long c = grid_.cell(p);
  if (c < 0) return contains_scan(p);
  const std::uint8_t side = grid_.side[static_cast<std::size_t>(c)];
  if (side != 0) return side == 1;
  // beyond a supporting line by more than the tolerance (and the rounding
  // of the product): outside, as the parity below would find
  double e;
  if (beyond_support(p, static_cast<std::size_t>(c), kBoundaryTol + rounding_slack(p), e))
    return false;
  // near the waterline: contains_scan's parity over the band's segments, and
  // its distance test only when inside: the nearest segment (in the cell's
  // list) is within 1e-9 m exactly when one of the band's is (a segment
  // outside the band is more than 2e-9 m away in y), so the answer is the same
  if (!band_parity(p)) return false;
  double min_d2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t t = grid_.start[static_cast<std::size_t>(c)]; t < grid_.start[static_cast<std::size_t>(c) + 1]; ++t)
    min_d2 = std::min(min_d2, segment_distance_sq(segments_[grid_.list[t]], p));
  return min_d2 > kBoundaryTol * kBoundaryTol;
}

bool Hull::band_parity(const Vec2& p) const {
  bool inside = false;
  const long nb = static_cast<long>(bands_.size());
  const long band = std::clamp(static_cast<long>(std::floor((p.y() - band_y0_) / band_h_)), 0L, nb - 1);
  for (std::uint32_t j : bands_[static_cast<std::size_t>(band)]) {
    const Vec2& a = segments_[j].a;
    const Vec2& b = segments_[j].b;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

bool Hull::contains_search(const Vec2& p, ContainsMemo& m) const {
  // the distances below are computed within far less than 1e-9 m per metre
  // of coordinates: the allowance covers their rounding
  const double slack = rounding_slack(p);
  // contains()'s quick answers first, remembered too: outside the box, a
  // point keeps the answer while it stays outside (it moves by less than
  // how far it is beyond one of the box's sides); in a cell that is surely
  // inside or outside, while it moves by less than the cell's lower bound
  // dlo of the distance to the waterline, less 1e-9 m (it stays on its side
  // and farther than 1e-9 m from the waterline, whichever cell it reaches)
  if (p.x() <= bounds_.lo.x() || p.x() >= bounds_.hi.x() || p.y() <= bounds_.lo.y() ||
      p.y() >= bounds_.hi.y()) {
    const double out = std::max(std::max(bounds_.lo.x() - p.x(), p.x() - bounds_.hi.x()),
                                std::max(bounds_.lo.y() - p.y(), p.y() - bounds_.hi.y()));
    m.p = p;
    m.radius = out - slack;
    m.hull = uid_;
    m.inside = false;
    return false;
  }
  const long c = grid_.cell(p);
  if (c >= 0 && grid_.side[static_cast<std::size_t>(c)] != 0) {
    const std::size_t k = static_cast<std::size_t>(c);
    m.p = p;
    m.radius = static_cast<double>(grid_.dlo[k]) - kBoundaryTol - slack;
    m.hull = uid_;
    m.inside = grid_.side[k] == 1;
    return m.inside;
  }
  // near the waterline but beyond a supporting line: outside, and the
  // answer holds while the point moves by less than how far beyond it is
  double e;
  if (c >= 0 && beyond_support(p, static_cast<std::size_t>(c), kBoundaryTol + slack, e)) {
    m.p = p;
    m.radius = e - kBoundaryTol - slack;
    m.hull = uid_;
    m.inside = false;
    return false;
  }
  bool in;
  double d = 0;
  if (c < 0) {
    in = contains(p);
    nearest_segment(p, &d);   // the distance to the waterline
  } else {
    // contains() and nearest_segment(p, &d) in one pass, the same answers:
    // contains()'s parity over the band; the smallest squared distance over
    // the cell's candidates is both contains()'s min_d2 and the one that
    // nearest_segment() takes the root of (the minimum does not depend on
    // how it is found)
    const bool parity = band_parity(p);
    double min_d2 = std::numeric_limits<double>::infinity();
    const std::uint32_t* it = grid_.list.data() + grid_.start[static_cast<std::size_t>(c)];
    const std::uint32_t* end = grid_.list.data() + grid_.start[static_cast<std::size_t>(c) + 1];
    for (; it != end; ++it) min_d2 = std::min(min_d2, segment_distance_sq(segments_[*it], p));
    in = parity && min_d2 > kBoundaryTol * kBoundaryTol;
    d = std::sqrt(min_d2);
  }
  m.p = p;
  m.radius = d - kBoundaryTol - slack;
  m.hull = uid_;
  m.inside = in;
  return in;
}

bool Hull::contains_scan(const Vec2& p) const {
  if (p.x() <= bounds_.lo.x() || p.x() >= bounds_.hi.x() || p.y() <= bounds_.lo.y() ||
      p.y() >= bounds_.hi.y())
    return false;
  bool inside = false;
  double min_d2 = std::numeric_limits<double>::infinity();
  const long nb = static_cast<long>(bands_.size());
  const long band = std::clamp(static_cast<long>(std::floor((p.y() - band_y0_) / band_h_)), 0L, nb - 1);
  for (std::uint32_t j : bands_[static_cast<std::size_t>(band)]) {
    const HullSegment& s = segments_[j];
    const Vec2& a = s.a;
    const Vec2& b = s.b;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
    min_d2 = std::min(min_d2, segment_distance_sq(s, p));
  }
  return inside && min_d2 > kBoundaryTol * kBoundaryTol;
}

std::size_t Hull::nearest_segment(const Vec2& p, double* distance) const {
  const long c = grid_.cell(p);
  if (c < 0) return nearest_scan(p, distance);
  // the cell's candidates hold every segment that can be nearest, in
  // ascending order: the same strict comparison picks the same one
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::uint32_t* it = grid_.list.data() + grid_.start[static_cast<std::size_t>(c)];
  const std::uint32_t* end = grid_.list.data() + grid_.start[static_cast<std::size_t>(c) + 1];
  for (; it != end; ++it) {
    const double d2 = segment_distance_sq(segments_[*it], p);
    if (d2 < best_d2) { best_d2 = d2; best = *it; }
  }
  if (distance) *distance = std::sqrt(best_d2);
  return best;
}

std::size_t Hull::nearest_segment_search(const Vec2& p, NearestMemo& m) const {
  const long c = grid_.cell(p);
  // nearest_segment's search (the same candidates in the same order, the
  // same strict comparison), with the second smallest distance besides
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity(), second_d2 = best_d2;
  auto take = [&](std::size_t j) {
    const double d2 = segment_distance_sq(segments_[j], p);
    if (d2 < best_d2) { second_d2 = best_d2; best_d2 = d2; best = j; }
    else if (d2 < second_d2) second_d2 = d2;   // (a tie: no radius)
  };
  if (c < 0) {
    for (std::size_t j = 0; j < segments_.size(); ++j) take(j);
  } else {
    const std::uint32_t* it = grid_.list.data() + grid_.start[static_cast<std::size_t>(c)];
    const std::uint32_t* end = grid_.list.data() + grid_.start[static_cast<std::size_t>(c) + 1];
    for (; it != end; ++it) take(*it);
  }
  // the distances are computed within far less than 1e-9 m per metre of
  // coordinates: the allowance covers their rounding and the motion's
  const double slack = rounding_slack(p);
  m.p = p;
  m.cell = c;
  // the second nearest of all segments: of the cell's candidates, or one
  // left out of its list, farther than dfar
  double second = std::sqrt(second_d2);
  if (c >= 0) second = std::min(second, static_cast<double>(grid_.dfar[static_cast<std::size_t>(c)]));
  m.radius = 0.5 * (second - std::sqrt(best_d2)) - slack;
  m.hull = uid_;
  m.j = static_cast<std::uint32_t>(best);
  return best;
}

std::size_t Hull::nearest_scan(const Vec2& p, double* distance) const {
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < segments_.size(); ++j) {
    const double d2 = segment_distance_sq(segments_[j], p);
    if (d2 < best_d2) { best_d2 = d2; best = j; }
  }
  if (distance) *distance = std::sqrt(best_d2);
  return best;
}

Vec2 Hull::closest_boundary_point(const Vec2& p) const {
  const HullSegment& s = segments_[nearest_segment(p)];
  double along = 0;
  segment_distance_sq(s, p, &along);
  return s.a + along * s.t;
}

}  // namespace levelice
