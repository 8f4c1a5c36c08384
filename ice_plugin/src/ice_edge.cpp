// Ice edge polyline with its btDbvt broadphase index.
#include "levelice/ice/ice_edge.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvt.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace levelice {

// Bullet is single precision here: leaf boxes are inflated by a margin that
// covers float rounding of coordinates up to ~100 km (ulp 8 mm at 1e5 m).
static constexpr double kLeafMargin = 0.02;
// A leaf box is made this much larger again when it has to change, and left
// alone while the segment's box stays inside it (Box2D's fat boxes): nodes
// moved by clearing or split off by refinement rarely need a tree update.
// Queries are conservative either way (every user tests exactly after).
static constexpr double kLeafFat = 0.05;

struct IceEdge::Index {
  btDbvt tree;
  std::vector<btDbvtNode*> leaf;  // per node id: leaf of segment id -> next
};

namespace {
btDbvtVolume volume_of(const Box2& b) {
  return btDbvtVolume::FromMM(
      btVector3(static_cast<btScalar>(b.lo.x()), static_cast<btScalar>(b.lo.y()), btScalar(-1)),
      btVector3(static_cast<btScalar>(b.hi.x()), static_cast<btScalar>(b.hi.y()), btScalar(1)));
}
}  // namespace

IceEdge::IceEdge(const Vec2& from, const Vec2& to, double spacing)
    : spacing_(spacing), index_(std::make_unique<Index>()) {
  build({from, to});
}

IceEdge::IceEdge(const std::vector<Vec2>& points, double spacing)
    : spacing_(spacing), index_(std::make_unique<Index>()) {
  build(points);
}

IceEdge::IceEdge(IceEdge&&) noexcept = default;
IceEdge& IceEdge::operator=(IceEdge&&) noexcept = default;
IceEdge::~IceEdge() = default;

IceEdge::IceEdge(const IceEdge& o)
    : spacing_(o.spacing_), nodes_(o.nodes_), free_(o.free_), pending_free_(o.pending_free_),
      head_(o.head_), tail_(o.tail_), live_(o.live_), index_(std::make_unique<Index>()),
      edits_(o.edits_), edit_count_(o.edit_count_) {
  index_->leaf.assign(nodes_.size(), nullptr);
  long_pos_.assign(nodes_.size(), kNone);
  for (NodeId id = head_; id != kNone && nodes_[id].next != kNone; id = nodes_[id].next)
    update_leaf(id);
}

IceEdge& IceEdge::operator=(const IceEdge& o) {
  if (this != &o) *this = IceEdge(o);
  return *this;
}

void IceEdge::build(const std::vector<Vec2>& points) {
  assert(points.size() >= 2);
  NodeId prev = kNone;
  for (const Vec2& p : points) {
    const NodeId id = alloc(p);
    nodes_[id].prev = prev;
    if (prev != kNone) nodes_[prev].next = id; else head_ = id;
    prev = id;
  }
  tail_ = prev;
  for (NodeId id = head_; id != tail_; id = nodes_[id].next) update_leaf(id);
}

IceEdge::NodeId IceEdge::alloc(const Vec2& p) {
  NodeId id;
  if (!free_.empty()) {
    id = free_.back();
    free_.pop_back();
  } else {
    id = static_cast<NodeId>(nodes_.size());
    nodes_.emplace_back();
    index_->leaf.push_back(nullptr);
    long_pos_.push_back(kNone);
  }
  Node& n = nodes_[id];
  n.p = p;
  n.prev = n.next = kNone;
  n.alive = true;
  ++live_;
  log_edit(id);
  return id;
}

void IceEdge::log_edit(NodeId id) {
  constexpr std::size_t kLimit = 65536;
  if (edits_.size() >= kLimit) edits_.erase(edits_.begin(), edits_.begin() + kLimit / 2);
  edits_.push_back(id);
  ++edit_count_;
}

void IceEdge::set_long(NodeId id, bool is_long) {
  NodeId& pos = long_pos_[id];
  if (is_long == (pos != kNone)) return;
  if (is_long) {
    pos = static_cast<NodeId>(long_.size());
    long_.push_back(id);
  } else {
    const NodeId last = long_.back();
    long_[pos] = last;
    long_pos_[last] = pos;
    long_.pop_back();
    pos = kNone;
  }
}

void IceEdge::update_leaf(NodeId id) {
  const NodeId nx = nodes_[id].next;
  if (nx == kNone) { remove_leaf(id); return; }
  // the same length and comparison as refine()'s
  set_long(id, (nodes_[nx].p - nodes_[id].p).norm() > 1.5 * spacing_);
  Box2 b;
  b.expand(nodes_[id].p);
  b.expand(nodes_[nx].p);
  b.inflate(kLeafMargin);
  btDbvtNode*& leaf = index_->leaf[id];
  if (leaf && leaf->volume.Contain(volume_of(b))) return;
  b.inflate(kLeafFat);
  if (leaf) {
    btDbvtVolume v = volume_of(b);
    index_->tree.update(leaf, v);
  } else {
    leaf = index_->tree.insert(volume_of(b), reinterpret_cast<void*>(static_cast<std::uintptr_t>(id)));
  }
}

void IceEdge::remove_leaf(NodeId id) {
  set_long(id, false);
  btDbvtNode*& leaf = index_->leaf[id];
  if (leaf) {
    index_->tree.remove(leaf);
    leaf = nullptr;
  }
}

void IceEdge::query_segments(const Box2& box, const std::function<void(NodeId)>& f) const {
  struct Collector : btDbvt::ICollide {
    const std::function<void(NodeId)>* fn;
    void Process(const btDbvtNode* leaf) override {
      (*fn)(static_cast<NodeId>(reinterpret_cast<std::uintptr_t>(leaf->data)));
    }
  } c;
  c.fn = &f;
  if (index_->tree.m_root) index_->tree.collideTV(index_->tree.m_root, volume_of(box), c);
}

void IceEdge::query_segments(const Box2& box, std::vector<NodeId>& out) const {
  query_segments_unsorted(box, out);
  std::sort(out.begin(), out.end());
}

void IceEdge::query_segments_unsorted(const Box2& box, std::vector<NodeId>& out) const {
  out.clear();
  struct Collector : btDbvt::ICollide {
    std::vector<NodeId>* out;
    void Process(const btDbvtNode* leaf) override {
      out->push_back(static_cast<NodeId>(reinterpret_cast<std::uintptr_t>(leaf->data)));
    }
  } c;
  c.out = &out;
  if (index_->tree.m_root) index_->tree.collideTV(index_->tree.m_root, volume_of(box), c);
}

std::size_t IceEdge::refine(const Box2& box) {
  // the long segments whose broadphase box overlaps `box`: the same test as
  // the tree query's at its leaves (an overlapping leaf's ancestors, which
  // hold it, overlap too), so the same segments, sorted by id as a query's
  std::vector<NodeId> segs;
  const btDbvtVolume vol = volume_of(box);
  for (NodeId id : long_)
    if (Intersect(index_->leaf[id]->volume, vol)) segs.push_back(id);
  if (segs.empty()) return 0;
  std::sort(segs.begin(), segs.end());
  std::size_t added = 0;
  for (NodeId id : segs) {
    const Vec2 a = nodes_[id].p;
    const Vec2 b = nodes_[nodes_[id].next].p;
    const double len = (b - a).norm();
    if (len <= 1.5 * spacing_) continue;
    // clip the segment's parameter range (in m from a) to the box (Liang-Barsky)
    const Vec2 d = (b - a) / len;
    double t0 = 0, t1 = len;
    bool empty = false;
    for (int k = 0; k < 2 && !empty; ++k) {
      const double lo = box.lo(k), hi = box.hi(k);
      if (std::abs(d(k)) < 1e-15) {
        if (a(k) < lo || a(k) > hi) empty = true;
        continue;
      }
      double ta = (lo - a(k)) / d(k), tb = (hi - a(k)) / d(k);
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) empty = true;
    }
    if (empty) continue;
    // grid points k*spacing from a, strictly inside (0, len), covering [t0, t1]
    const long k0 = std::max(1L, static_cast<long>(std::floor(t0 / spacing_)));
    const long k1 = static_cast<long>(std::ceil(t1 / spacing_));
    NodeId at = id;
    for (long k = k0; k <= k1; ++k) {
      const double t = static_cast<double>(k) * spacing_;
      if (t >= len - 0.5 * spacing_) break;
      at = insert_after(at, a + t * d);
      ++added;
    }
  }
  return added;
}

IceEdge::NodeId IceEdge::insert_after(NodeId id, const Vec2& p) {
  const NodeId n = alloc(p);
  const NodeId nx = nodes_[id].next;
  nodes_[n].prev = id;
  nodes_[n].next = nx;
  nodes_[id].next = n;
  if (nx != kNone) nodes_[nx].prev = n; else tail_ = n;
  update_leaf(id);
  update_leaf(n);
  return n;
}

void IceEdge::erase(NodeId id) {
  assert(alive(id) && id != head_ && id != tail_);
  const NodeId pv = nodes_[id].prev, nx = nodes_[id].next;
  nodes_[pv].next = nx;
  nodes_[nx].prev = pv;
  remove_leaf(id);
  nodes_[id].alive = false;
  nodes_[id].prev = nodes_[id].next = kNone;
  pending_free_.push_back(id);
  --live_;
  update_leaf(pv);
  log_edit(id);
}

void IceEdge::move(NodeId id, const Vec2& p) {
  log_edit(id);
  nodes_[id].p = p;
  update_leaf(id);
  if (nodes_[id].prev != kNone) update_leaf(nodes_[id].prev);
}

void IceEdge::release_freed() {
  // reuse in a deterministic order
  std::sort(pending_free_.begin(), pending_free_.end(), std::greater<>());
  free_.insert(free_.end(), pending_free_.begin(), pending_free_.end());
  pending_free_.clear();
}

std::vector<Vec2> IceEdge::polyline() const {
  std::vector<Vec2> out;
  out.reserve(live_);
  for (NodeId id = head_; id != kNone; id = nodes_[id].next) out.push_back(nodes_[id].p);
  return out;
}

double IceEdge::length() const {
  double s = 0;
  for (NodeId id = head_; nodes_[id].next != kNone; id = nodes_[id].next)
    s += (nodes_[nodes_[id].next].p - nodes_[id].p).norm();
  return s;
}

}  // namespace levelice
