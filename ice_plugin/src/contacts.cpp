// Contact detection (MODEL.md §4.1-4.2): which ice nodes are inside the
// waterline, grouped into contact zones, with the cache that follows them
// from step to step.  The loads of those zones are in icebreaking.cpp.  See
// the design note in icebreaking.hpp.
#include "levelice/ice/icebreaking.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace levelice {

Box2 hull_box_earth(const Hull& hull, const Pose2& pose) {
  const Box2& b = hull.bounds();
  Box2 out;
  out.expand(pose.to_earth({b.lo.x(), b.lo.y()}));
  out.expand(pose.to_earth({b.lo.x(), b.hi.y()}));
  out.expand(pose.to_earth({b.hi.x(), b.lo.y()}));
  out.expand(pose.to_earth({b.hi.x(), b.hi.y()}));
  return out;
}

// -- contact detection ------------------------------------------------------

namespace {

// Where the edge segment p_out -> p_in (B) crosses the waterline: the crossing
// nearest to p_in.  Falls back to p_out when it lies on the waterline.
Vec2 waterline_crossing(const Hull& hull, const Vec2& p_out, const Vec2& p_in) {
  const double best_t = hull.last_crossing(p_out, p_in);
  if (best_t < 0) return hull.closest_boundary_point(p_out);
  return p_out + best_t * (p_in - p_out);
}

// Contact zones from the list of the nodes strictly inside the hull, in key
// order (MODEL.md §4.1): runs of consecutive inside nodes, each starting
// where the previous node is outside, in the list's order.
// `is_inside(id)` must answer membership in `inside` (kNone: false).
template <class IsInside>
void build_zones(const IceEdge& edge, const Hull& hull, const PoseFrame& fr,
                 const std::vector<IceEdge::NodeId>& inside, const IsInside& is_inside,
                 ContactSet& out) {
  std::size_t nz = 0;
  for (IceEdge::NodeId id : inside) {
    if (is_inside(edge.prev(id))) continue;
    if (nz == out.zones.size()) out.zones.emplace_back();
    ContactZone& z = out.zones[nz++];
    z.nodes.clear();
    z.path_B.clear();
    const IceEdge::NodeId before = edge.prev(id);
    IceEdge::NodeId last = id;
    for (IceEdge::NodeId k = id; is_inside(k); k = edge.next(k)) {
      z.nodes.push_back(k);
      last = k;
    }
    const IceEdge::NodeId after = edge.next(last);
    if (before != IceEdge::kNone)
      z.path_B.push_back(waterline_crossing(hull, fr.to_body(edge.position(before)),
                                            fr.to_body(edge.position(id))));
    for (IceEdge::NodeId k : z.nodes) z.path_B.push_back(fr.to_body(edge.position(k)));
    if (after != IceEdge::kNone)
      z.path_B.push_back(waterline_crossing(hull, fr.to_body(edge.position(after)),
                                            fr.to_body(edge.position(last))));
  }
  out.zones.resize(nz);
}

constexpr double kCacheSlack = 1e-6;  // m, allowance for rounding in the cache's bounds

}  // namespace

ContactSet find_contacts(const IceEdge& edge, const Hull& hull, const Pose2& pose,
                         ContactScratch* scratch) {
  ContactScratch local;
  ContactScratch& sc = scratch ? *scratch : local;
  ContactSet out;
  const PoseFrame fr(pose);
  Box2 box = hull_box_earth(hull, pose);
  box.inflate(1e-3);
  edge.query_segments(box, sc.segments);
  out.candidates = sc.segments.size();

  // candidate nodes: segment starts and ends, each tested once
  sc.inside.clear();
  for (IceEdge::NodeId id : sc.segments) {
    sc.inside.push_back(id);
    if (edge.next(id) != IceEdge::kNone) sc.inside.push_back(edge.next(id));
  }
  // in key order (IceEdge: the order results depend on)
  auto by_key = [&](IceEdge::NodeId a, IceEdge::NodeId b) { return edge.key(a) < edge.key(b); };
  std::sort(sc.inside.begin(), sc.inside.end(), by_key);
  sc.inside.erase(std::unique(sc.inside.begin(), sc.inside.end()), sc.inside.end());
  // keep those strictly inside the hull (sorted order is kept)
  sc.inside.erase(std::remove_if(sc.inside.begin(), sc.inside.end(),
                                 [&](IceEdge::NodeId id) {
                                   return !hull.contains(fr.to_body(edge.position(id)));
                                 }),
                  sc.inside.end());
  auto is_inside = [&](IceEdge::NodeId id) {
    return id != IceEdge::kNone &&
           std::binary_search(sc.inside.begin(), sc.inside.end(), id, by_key);
  };
  build_zones(edge, hull, fr, sc.inside, is_inside, out);
  return out;
}

// -- the contact cache ----------------------------------------------------------

void ContactCache::grow(std::size_t pool) {
  if (gen_.size() >= pool) return;
  gen_.resize(pool, 0);
  visit_.resize(pool, 0);
  in_stamp_.resize(pool, 0);
  contains_.resize(pool);
}

std::uint32_t ContactCache::next_visit() {
  if (++visit_stamp_ == 0) {   // wrapped: start the stamps again
    std::fill(visit_.begin(), visit_.end(), 0);
    visit_stamp_ = 1;
  }
  return visit_stamp_;
}

// The box and grid rejections are inline (they answer most of rebuild()'s
// calls); the rest is classify_near's.
inline bool ContactCache::classify(const IceEdge& edge, const Hull& hull, IceEdge::NodeId id,
                                   double& d, bool& in) const {
  const Vec2 p = ref_frame_.to_body(edge.position(id));
  // distance to the hull's box first: most nodes are farther than M
  const Box2& hb = hull.bounds();
  const double bx = std::max({hb.lo.x() - p.x(), p.x() - hb.hi.x(), 0.0});
  const double by = std::max({hb.lo.y() - p.y(), p.y() - hb.hi.y(), 0.0});
  if (bx * bx + by * by > margin_ * margin_) return false;
  // then the grid's bound: most of the rest (the channel walls) are farther
  // than M from the waterline too, on the outside
  if (hull.outside_by_more_than(p, margin_)) return false;
  return classify_near(hull, p, d, in);
}

bool ContactCache::classify_near(const Hull& hull, const Vec2& p, double& d, bool& in) const {
  const std::size_t j = hull.nearest_segment(p, &d);
  // the side, from the pseudonormal at the nearest point (the outward
  // normal of the segment, or the bisector at a node), where it is
  // unambiguous
  in = false;
  if (d > 4 * kCacheSlack) {
    const HullSegment& sg = hull.segment(j);
    const double along = (p - sg.a).dot(sg.t);
    if (along <= 0) in = (p - sg.a).dot(hull.bisector(j)) > 0;
    else if (along >= sg.length) in = (p - sg.b).dot(hull.bisector((j + 1) % hull.size())) > 0;
    else in = (p - sg.a).dot(sg.n) < 0;
  }
  if (!in && d > margin_) return false;   // inside nodes are all kept, however deep
  // side undecided (on the waterline): tested at every search
  d = d > 4 * kCacheSlack ? d - kCacheSlack : -1.0;
  return true;
}

void ContactCache::follow(const IceEdge& edge, const Hull& hull) {
  if (!valid_) { seen_ = edge.edit_count(); return; }
  if (seen_ < edge.edit_log_start()) { valid_ = false; return; }   // edits lost: rebuild
  const std::vector<IceEdge::NodeId>& log = edge.edit_log();
  const std::size_t from = static_cast<std::size_t>(seen_ - edge.edit_log_start());
  seen_ = edge.edit_count();
  if (from >= log.size()) return;
  grow(edge.pool_size());
  // each edited node once, at its present position: older entries go stale
  const std::uint32_t stamp = next_visit();
  edited_.clear();
  for (std::size_t k = from; k < log.size(); ++k) {
    const IceEdge::NodeId id = log[k];
    if (visit_[id] == stamp) continue;
    visit_[id] = stamp;
    edited_.push_back(id);
  }
  auto by_d = [](const Entry& a, const Entry& b) { return a.d != b.d ? a.d < b.d : a.id < b.id; };
  for (IceEdge::NodeId id : edited_) {
    ++gen_[id];
    ++stale_;   // (at most one entry of it was current)
    double d;
    bool in;
    if (!edge.alive(id) || !classify(edge, hull, id, d, in)) continue;
    const Entry e{d, id, gen_[id]};
    if (in) inner_.push_back(e);
    else added_.insert(std::upper_bound(added_.begin(), added_.end(), e, by_d), e);
  }
  if (stale_ > 512 || added_.size() > 512) valid_ = false;
}

double ContactCache::moved(const Pose2& a, const Pose2& b, double rho) {
  const double move = std::hypot(a.x - b.x, a.y - b.y);
  return move + std::abs(a.psi - b.psi) * (rho + move);
}

double ContactCache::bound(const Pose2& p) const { return moved(p, ref_, rho_) + kCacheSlack; }

void ContactCache::rebuild(const IceEdge& edge, const Hull& hull, const Pose2& pose) {
  near_.clear();
  added_.clear();
  inner_.clear();
  stale_ = 0;
  grow(edge.pool_size());
  const std::uint32_t stamp = next_visit();
  ref_ = pose;
  ref_frame_ = PoseFrame(pose);
  rho_ = hull.radius() + margin_;
  seen_ = edge.edit_count();
  Box2 box = hull_box_earth(hull, pose);
  box.inflate(margin_ + 1e-3);
  edge.query_segments_unsorted(box, segments_);
  auto consider = [&](IceEdge::NodeId id) {
    if (visit_[id] == stamp) return;
    visit_[id] = stamp;
    double d;
    bool in;
    if (!classify(edge, hull, id, d, in)) return;
    (in ? inner_ : near_).push_back({d, id, gen_[id]});
  };
  for (IceEdge::NodeId id : segments_) {
    consider(id);
    if (edge.next(id) != IceEdge::kNone) consider(edge.next(id));
  }
  sort_near();
  valid_ = true;
  ++rebuilds_;
}

// near_ in (d, id) order, which is total (one entry per node): the order
// std::sort gave.  A counting pass puts the entries into kBuckets buckets of
// d (-1, on the waterline, in the first; bucket(d) does not decrease with d,
// so an entry of a later bucket has the larger d), in order of bucket;
// insertion then sorts each bucket, never moving an entry past its bucket's
// start (std::sort in a bucket of 16 or more).  About 4 entries a bucket:
// far fewer comparisons than std::sort.
void ContactCache::sort_near() {
  constexpr std::size_t kBuckets = 64;
  const double scale = static_cast<double>(kBuckets) / margin_;
  auto bucket = [&](double d) -> std::size_t {
    if (!(d > 0)) return 0;
    const double b = d * scale;
    return b < static_cast<double>(kBuckets - 1) ? static_cast<std::size_t>(b) : kBuckets - 1;
  };
  std::array<std::uint32_t, kBuckets + 1> start{};
  for (const Entry& e : near_) ++start[bucket(e.d) + 1];
  for (std::size_t b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
  std::array<std::uint32_t, kBuckets + 1> end = start;   // (each bucket's fill point, then its end)
  sort_buf_.resize(near_.size());
  for (const Entry& e : near_) sort_buf_[end[bucket(e.d)]++] = e;
  auto by_d = [](const Entry& a, const Entry& b) { return a.d != b.d ? a.d < b.d : a.id < b.id; };
  for (std::size_t b = 0; b < kBuckets; ++b) {
    const auto first = sort_buf_.begin() + start[b], last = sort_buf_.begin() + end[b];
    if (last - first < 16) {   // insertion: few entries (the usual)
      for (auto k = first + (first != last); k < last; ++k) {
        const Entry e = *k;
        auto at = k;
        for (; at > first && by_d(e, *(at - 1)); --at) *at = *(at - 1);
        *at = e;
      }
    } else {   // a crowded bucket (the waterline's d = -1 nodes of a towed run): not quadratic
      std::sort(first, last, by_d);
    }
  }
  near_.swap(sort_buf_);
}

ContactSet find_contacts(const IceEdge& edge, const Hull& hull, const Pose2& pose,
                         ContactCache& cache) {
  ContactSet out;
  find_contacts(edge, hull, pose, cache, out);
  return out;
}

void find_contacts(const IceEdge& edge, const Hull& hull, const Pose2& pose, ContactCache& cache,
                   ContactSet& out) {
  cache.follow(edge, hull);
  double delta = cache.valid_ ? cache.bound(pose) : 0;
  if (!cache.valid_ || delta >= 0.9 * cache.margin_) {
    cache.rebuild(edge, hull, pose);
    delta = cache.bound(pose);
  }
  const PoseFrame fr(pose);
  std::vector<IceEdge::NodeId>& inside = cache.inside_;
  auto is_inside = [&](IceEdge::NodeId id) {
    return id != IceEdge::kNone && id < cache.in_stamp_.size() && cache.in_stamp_[id] == cache.in_count_;
  };
  // A repeat of the last search (the Newmark iteration's next trial of the
  // same step) in the same edge and cache, at a pose whose points moved by
  // less than the last search's slack: every node keeps its answer, so the
  // inside nodes are the last search's, in its key order (sorted_, marked
  // by in_stamp_).  The move of a point within rho_ + margin_ of the
  // origin (every cached node: within the margin of the waterline at the
  // rebuild, which the pose has since left by less than the margin), half
  // the slack allowed for rounding.
  if (cache.last_ok_ && cache.last_edge_ == edge.uid() && cache.last_edits_ == edge.edit_count() &&
      cache.last_hull_ == hull.uid() && cache.last_rebuilds_ == cache.rebuilds_) {
    if (ContactCache::moved(pose, cache.last_pose_, cache.rho_ + cache.margin_) < 0.5 * cache.last_slack_) {
      inside.assign(cache.sorted_.begin(), cache.sorted_.end());
      out.candidates = 0;
      ++cache.repeated_;
      build_zones(edge, hull, fr, inside, is_inside, out);
      return;
    }
  }
  inside.clear();
  long tested = 0;
  double slack = std::numeric_limits<double>::infinity();   // this search's (see above)
  auto test = [&](IceEdge::NodeId id) {
    ++tested;
    const Vec2 p = fr.to_body(edge.position(id));
    double s = 0;
    if (id < cache.contains_.size() ? hull.contains(p, cache.contains_[id], s) : hull.contains(p))
      inside.push_back(id);
    slack = std::min(slack, s);
  };
  // outside (or on the waterline) at the rebuild: tested if they can have
  // come in; inside deeper than the pose can have moved: inside still.
  // (An untested node keeps its answer while the pose moves by less than
  // its d less delta: the slack's other part.)
  for (const ContactCache::Entry& e : cache.near_) {
    if (e.d > delta) { slack = std::min(slack, e.d - delta); break; }
    if (cache.gen_[e.id] == e.gen) test(e.id);
  }
  for (const ContactCache::Entry& e : cache.added_) {
    if (e.d > delta) { slack = std::min(slack, e.d - delta); break; }
    if (cache.gen_[e.id] == e.gen) test(e.id);
  }
  for (const ContactCache::Entry& e : cache.inner_) {
    if (cache.gen_[e.id] != e.gen) continue;
    if (e.d > delta) {
      inside.push_back(e.id);
      slack = std::min(slack, e.d - delta);
    } else {
      test(e.id);
    }
  }
  cache.tested_ += tested;
  out.candidates = static_cast<std::size_t>(tested);
  // zones in key order (IceEdge: the order results depend on).  The nodes
  // are distinct (one current entry per node), so the same count, each
  // marked inside at the last search, is the same set: in an unchanged edge
  // (keys change only by edits) its order is the last search's
  bool same = cache.sorted_edge_ != 0 && cache.sorted_edge_ == edge.uid() &&
              cache.sorted_edits_ == edge.edit_count() && inside.size() == cache.sorted_.size();
  for (std::size_t k = 0; same && k < inside.size(); ++k) {
    const IceEdge::NodeId id = inside[k];
    same = id < cache.in_stamp_.size() && cache.in_stamp_[id] == cache.in_count_;
  }
  if (same) {
    inside.assign(cache.sorted_.begin(), cache.sorted_.end());
    ++cache.reordered_;
  } else {
    std::sort(inside.begin(), inside.end(),
              [&](IceEdge::NodeId a, IceEdge::NodeId b) { return edge.key(a) < edge.key(b); });
    if (++cache.in_count_ == 0) {
      std::fill(cache.in_stamp_.begin(), cache.in_stamp_.end(), 0);
      cache.in_count_ = 1;
    }
    for (IceEdge::NodeId id : inside) cache.in_stamp_[id] = cache.in_count_;
    cache.sorted_.assign(inside.begin(), inside.end());
    cache.sorted_edge_ = edge.uid();
    cache.sorted_edits_ = edge.edit_count();
  }
  cache.last_ok_ = true;
  cache.last_pose_ = pose;
  cache.last_slack_ = slack;
  cache.last_edge_ = edge.uid();
  cache.last_edits_ = edge.edit_count();
  cache.last_hull_ = hull.uid();
  cache.last_rebuilds_ = cache.rebuilds_;
  build_zones(edge, hull, fr, inside, is_inside, out);
}

}  // namespace levelice
