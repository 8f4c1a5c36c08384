// Ice edge polyline with its btDbvt broadphase index (leaves: chunks of
// consecutive segments; see the file comment of ice_edge.hpp).
#include "levelice/ice/ice_edge.hpp"

#include <atomic>

#include <BulletCollision/BroadphaseCollision/btDbvt.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace levelice {

// Bullet is single precision here: boxes are inflated by a margin that
// covers float rounding of coordinates up to ~100 km (ulp 8 mm at 1e5 m).
static constexpr double kLeafMargin = 0.02;
// A chunk's box is made this much larger when it has to grow, and left alone
// while its segments stay inside it (Box2D's fat boxes).  Queries are
// conservative either way: every user tests exactly after.
static constexpr double kLeafFat = 0.1;
// Chunks: built with kChunkBuild nodes, split in two past kChunkSplit.
static constexpr std::uint32_t kChunkBuild = 32, kChunkSplit = 64;

struct IceEdge::Index {
  struct Chunk {
    NodeId first = kNone;        // its nodes: first and the count - 1 that follow it
    std::uint32_t count = 0;
    std::uint32_t longs = 0;     // segments of it longer than 1.5 spacing (refine()'s work)
    btDbvtNode* leaf = nullptr;  // box of the chunk's segments (node -> next)
    bool dirty = false;          // its leaf's box is to become `pending` (flush())
    btDbvtVolume pending;
  };
  btDbvt tree;                        // one leaf per chunk
  std::vector<Chunk> chunks;
  std::vector<std::uint32_t> free_chunks;
  std::vector<std::uint32_t> dirty;   // chunks whose box grew since the last flush(), in order

  // The boxes that grew are put into the tree here, each once, however many
  // times it grew since: a leaf's box is what it would have been had each
  // growth been put in at once (the same merges in the same order), only
  // the tree's inner nodes differ (queries see the same leaves).
  void flush() {
    for (const std::uint32_t c : dirty) {
      Chunk& ch = chunks[c];
      if (!ch.dirty) continue;   // (emptied, or boxed exactly, since)
      ch.dirty = false;
      tree.update(ch.leaf, ch.pending);
    }
    dirty.clear();
  }

  // Leaves added one by one along a growing channel make the tree a comb
  // (depth ~ leaves / 10 was measured); it is rebuilt top-down once a
  // quarter as many leaves were added since the last rebuild as it holds
  // (amortized O(log n) per leaf; depth 11-19 for 250-1200 leaves measured).
  // Bullet's default bottom-up threshold (128) is O(n^3) per block and
  // leaves deep trees: 4.
  std::size_t added = 0;
  void grew() {
    ++added;
    const std::size_t n = static_cast<std::size_t>(tree.m_leaves);
    if (added < 64 || 4 * added < n) return;
    flush();
    tree.optimizeTopDown(4);   // (keeps the leaf nodes: Chunk::leaf stays valid)
    added = 0;
  }

  std::uint32_t new_chunk() {
    if (!free_chunks.empty()) {
      const std::uint32_t c = free_chunks.back();
      free_chunks.pop_back();
      return c;
    }
    chunks.emplace_back();
    return static_cast<std::uint32_t>(chunks.size() - 1);
  }
};

namespace {

btDbvtVolume volume_of(const Box2& b) {
  return btDbvtVolume::FromMM(
      btVector3(static_cast<btScalar>(b.lo.x()), static_cast<btScalar>(b.lo.y()), btScalar(-1)),
      btVector3(static_cast<btScalar>(b.hi.x()), static_cast<btScalar>(b.hi.y()), btScalar(1)));
}

void* as_data(std::uint32_t v) { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(v)); }
std::uint32_t of_data(const void* p) {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(p));
}

}  // namespace

std::uint64_t IceEdge::new_uid() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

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
      key_free_(o.key_free_), key_pending_(o.key_pending_), next_key_(o.next_key_),
      head_(o.head_), tail_(o.tail_), live_(o.live_), index_(std::make_unique<Index>()),
      edits_(o.edits_), edit_count_(o.edit_count_) {
  build_index();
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
  build_index();
}

// Chunks of kChunkBuild consecutive nodes from head to tail, and the tree of
// long segments, from scratch.
void IceEdge::build_index() {
  index_ = std::make_unique<Index>();
  for (Node& n : nodes_) {
    n.chunk = kNone;
    n.is_long = false;
  }
  NodeId id = head_;
  while (id != kNone) {
    const std::uint32_t c = index_->new_chunk();
    Index::Chunk& ch = index_->chunks[c];
    ch.first = id;
    Box2 b;
    for (; id != kNone && ch.count < kChunkBuild; id = nodes_[id].next) {
      nodes_[id].chunk = c;
      ++ch.count;
      b.expand(nodes_[id].p);
      if (nodes_[id].next != kNone) b.expand(nodes_[nodes_[id].next].p);
    }
    b.inflate(kLeafMargin + kLeafFat);
    ch.leaf = index_->tree.insert(volume_of(b), as_data(c));
  }
  for (NodeId k = head_; k != kNone; k = nodes_[k].next) touch(k);
  index_->flush();
}

IceEdge::NodeId IceEdge::alloc(const Vec2& p) {
  NodeId id;
  if (!free_.empty()) {
    id = free_.back();
    free_.pop_back();
  } else {
    id = static_cast<NodeId>(nodes_.size());
    nodes_.emplace_back();
  }
  // the key: the id the pool would have given had nothing been forgotten
  std::uint64_t key;
  if (!key_free_.empty()) {
    key = key_free_.back();
    key_free_.pop_back();
  } else {
    key = next_key_++;
  }
  Node& n = nodes_[id];
  n.p = p;
  n.prev = n.next = kNone;
  n.chunk = kNone;
  n.is_long = false;
  n.alive = true;
  n.key = key;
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

// The segment id -> next(id) was made or changed: its chunk's box grows to
// hold it, and its chunk counts it if it is long (the same length and
// comparison as refine()'s).
void IceEdge::touch(NodeId id) {
  Node& node = nodes_[id];
  const NodeId nx = node.next;
  Index::Chunk& ch = index_->chunks[node.chunk];
  const bool is_long = nx != kNone && (nodes_[nx].p - node.p).norm() > 1.5 * spacing_;
  if (is_long != node.is_long) {
    node.is_long = is_long;
    if (is_long) ++ch.longs; else --ch.longs;
  }
  if (nx == kNone) return;
  Box2 b;
  b.expand(node.p);
  b.expand(nodes_[nx].p);
  b.inflate(kLeafMargin);
  const btDbvtVolume v = volume_of(b);
  const btDbvtVolume& now = ch.dirty ? ch.pending : ch.leaf->volume;
  if (now.Contain(v)) return;
  b.inflate(kLeafFat);
  btDbvtVolume grown;
  Merge(now, volume_of(b), grown);
  ch.pending = grown;   // into the tree at the next flush()
  if (!ch.dirty) {
    ch.dirty = true;
    index_->dirty.push_back(node.chunk);
  }
}

void IceEdge::query_segments(const Box2& box, const std::function<void(NodeId)>& f) const {
  std::vector<NodeId> ids;
  query_segments_unsorted(box, ids);
  for (NodeId id : ids) f(id);
}

void IceEdge::query_segments(const Box2& box, std::vector<NodeId>& out) const {
  query_segments_unsorted(box, out);
  std::sort(out.begin(), out.end(),
            [this](NodeId a, NodeId b) { return nodes_[a].key < nodes_[b].key; });
}

void IceEdge::query_segments_unsorted(const Box2& box, std::vector<NodeId>& out) const {
  out.clear();
  index_->flush();
  // the chunks the box meets, then their segments whose box (inflated by
  // the margin, in double) meets it
  struct Collector : btDbvt::ICollide {
    const IceEdge* edge;
    Box2 box;
    std::vector<NodeId>* out;
    void Process(const btDbvtNode* leaf) override {
      const Index::Chunk& c = edge->index_->chunks[of_data(leaf->data)];
      // (the same test as ever, on locals: the pushes below cannot alias
      // them, so a segment's end b is read once and is the next one's a)
      const Node* nodes = edge->nodes_.data();
      const double xlo = box.lo.x(), xhi = box.hi.x(), ylo = box.lo.y(), yhi = box.hi.y();
      NodeId id = c.first;
      if (c.count == 0) return;
      double ax = nodes[id].p.x(), ay = nodes[id].p.y();
      for (std::uint32_t k = 0; k < c.count; ++k) {
        const NodeId nx = nodes[id].next;
        if (nx == kNone) break;   // the tail: the last node of its chunk (chunks are runs)
        const double bx = nodes[nx].p.x(), by = nodes[nx].p.y();
        if (std::min(ax, bx) - kLeafMargin <= xhi && std::max(ax, bx) + kLeafMargin >= xlo &&
            std::min(ay, by) - kLeafMargin <= yhi && std::max(ay, by) + kLeafMargin >= ylo)
          out->push_back(id);
        id = nx;
        ax = bx;
        ay = by;
      }
    }
  } c;
  c.edge = this;
  c.box = box;
  c.out = &out;
  if (index_->tree.m_root) index_->tree.collideTV(index_->tree.m_root, volume_of(box), c);
}

std::size_t IceEdge::refine(const Box2& box) {
  // the long segments of the chunks whose box overlaps `box` (a conservative
  // test: the clip below decides), in key order
  struct Collector : btDbvt::ICollide {
    const IceEdge* edge;
    std::vector<NodeId>* out;
    void Process(const btDbvtNode* leaf) override {
      const Index::Chunk& c = edge->index_->chunks[of_data(leaf->data)];
      if (c.longs == 0) return;
      NodeId id = c.first;
      for (std::uint32_t k = 0; k < c.count; ++k, id = edge->nodes_[id].next)
        if (edge->nodes_[id].is_long) out->push_back(id);
    }
  } col;
  std::vector<NodeId> segs;
  col.edge = this;
  col.out = &segs;
  index_->flush();
  if (!index_->tree.m_root) return 0;
  index_->tree.collideTV(index_->tree.m_root, volume_of(box), col);
  if (segs.empty()) return 0;
  std::sort(segs.begin(), segs.end(),
            [this](NodeId a, NodeId b) { return nodes_[a].key < nodes_[b].key; });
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
  index_->flush();
  return added;
}

IceEdge::NodeId IceEdge::insert_after(NodeId id, const Vec2& p) {
  return insert_one(id, p, true);
}

IceEdge::NodeId IceEdge::insert_run_after(NodeId id, const Vec2* pts, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) id = insert_one(id, pts[k], k + 1 == n);
  return id;
}

// insert_after; with touch_new false the new node's segment (to id's old
// next) is not boxed: the caller inserts after the new node next, and that
// boxes its segment as it ends up.  Chunk boxes only need to hold the
// segments when the tree is next read (nothing reads it in between; a split
// boxes its halves exactly), and no result depends on a box beyond that:
// every query tests the segments exactly and its users follow sets or keys.
IceEdge::NodeId IceEdge::insert_one(NodeId id, const Vec2& p, bool touch_new) {
  const NodeId n = alloc(p);
  const NodeId nx = nodes_[id].next;
  nodes_[n].prev = id;
  nodes_[n].next = nx;
  nodes_[id].next = n;
  if (nx != kNone) nodes_[nx].prev = n; else tail_ = n;
  // n joins id's chunk (it comes right after id, so the chunk stays a run)
  const std::uint32_t c = nodes_[id].chunk;
  nodes_[n].chunk = c;
  ++index_->chunks[c].count;
  touch(id);
  if (touch_new) touch(n);
  if (index_->chunks[c].count > kChunkSplit) {
    // split the chunk in two halves, each boxed exactly (plus the fat)
    Index::Chunk& a = index_->chunks[c];
    const std::uint32_t half = a.count / 2, rest = a.count - half;
    NodeId m = a.first;
    Box2 ba;
    std::uint32_t longs_a = 0;
    for (std::uint32_t k = 0; k < half; ++k, m = nodes_[m].next) {
      ba.expand(nodes_[m].p);
      if (nodes_[m].next != kNone) ba.expand(nodes_[nodes_[m].next].p);
      longs_a += nodes_[m].is_long ? 1u : 0u;
    }
    const std::uint32_t longs_b = a.longs - longs_a;
    a.count = half;
    a.longs = longs_a;
    const std::uint32_t c2 = index_->new_chunk();   // (may move the chunks)
    Index::Chunk& a1 = index_->chunks[c];
    Index::Chunk& b2 = index_->chunks[c2];
    b2.first = m;
    b2.count = rest;
    b2.longs = longs_b;
    Box2 bb;
    NodeId k2 = m;
    for (std::uint32_t k = 0; k < rest; ++k, k2 = nodes_[k2].next) {
      nodes_[k2].chunk = c2;
      bb.expand(nodes_[k2].p);
      if (nodes_[k2].next != kNone) bb.expand(nodes_[nodes_[k2].next].p);
    }
    ba.inflate(kLeafMargin + kLeafFat);
    bb.inflate(kLeafMargin + kLeafFat);
    btDbvtVolume va = volume_of(ba);
    a1.dirty = false;   // (its growth since the last flush is replaced)
    index_->tree.update(a1.leaf, va);
    b2.leaf = index_->tree.insert(volume_of(bb), as_data(c2));
    index_->grew();
  }
  return n;
}

// Takes id out of the list, its chunk and the long tree (the caller touches
// the segment that replaces id's).
void IceEdge::unlink(NodeId id) {
  const NodeId pv = nodes_[id].prev, nx = nodes_[id].next;
  if (pv != kNone) nodes_[pv].next = nx; else head_ = nx;
  if (nx != kNone) nodes_[nx].prev = pv; else tail_ = pv;
  const std::uint32_t c = nodes_[id].chunk;
  Index::Chunk& ch = index_->chunks[c];
  --ch.count;
  if (nodes_[id].is_long) {
    --ch.longs;
    nodes_[id].is_long = false;
  }
  if (ch.count == 0) {
    index_->tree.remove(ch.leaf);
    ch = Index::Chunk{};
    index_->free_chunks.push_back(c);
  } else if (ch.first == id) {
    ch.first = nx;   // the chunk's next node: it is a run
  }
  nodes_[id].alive = false;
  nodes_[id].prev = nodes_[id].next = kNone;
  nodes_[id].chunk = kNone;
  --live_;
}

void IceEdge::erase(NodeId id) { erase_one(id, true); }

// erase; with touch_prev false the segment left before id is not boxed:
// the caller erases its new next too (erase_nodes), and that boxes it
void IceEdge::erase_one(NodeId id, bool touch_prev) {
  assert(alive(id) && id != head_ && id != tail_);
  const NodeId pv = nodes_[id].prev;
  unlink(id);
  pending_free_.push_back(id);
  key_pending_.push_back(nodes_[id].key);
  if (touch_prev) touch(pv);
  log_edit(id);
}

void IceEdge::erase_nodes(const std::vector<NodeId>& ids) {
  for (std::size_t k = 0; k < ids.size(); ++k) {
    // the segment before ids[k] is boxed when the run ends (the next id is
    // not the one after ids[k]); inside a run the next erase would replace
    // it (insert_one's comment: nothing reads the boxes in between)
    const NodeId after = nodes_[ids[k]].next;
    erase_one(ids[k], k + 1 == ids.size() || ids[k + 1] != after);
  }
}

void IceEdge::move(NodeId id, const Vec2& p) {
  log_edit(id);
  nodes_[id].p = p;
  touch(id);
  if (nodes_[id].prev != kNone) touch(nodes_[id].prev);
}

void IceEdge::release_freed() {
  index_->flush();
  // reuse in a deterministic order (ids and keys alike)
  std::sort(pending_free_.begin(), pending_free_.end(), std::greater<>());
  free_.insert(free_.end(), pending_free_.begin(), pending_free_.end());
  pending_free_.clear();
  std::sort(key_pending_.begin(), key_pending_.end(), std::greater<>());
  key_free_.insert(key_free_.end(), key_pending_.begin(), key_pending_.end());
  key_pending_.clear();
}

std::size_t IceEdge::forget_far(const Vec2& centre, double keep_distance, double tolerance) {
  const double keep2 = keep_distance * keep_distance;
  auto far = [&](NodeId id) { return (nodes_[id].p - centre).squaredNorm() > keep2; };
  std::size_t removed = 0;
  std::vector<NodeId> run;
  std::vector<char> keep;
  std::vector<std::pair<std::size_t, std::size_t>> stack;
  NodeId id = head_;
  while (id != kNone) {
    if (!far(id)) { id = nodes_[id].next; continue; }
    run.clear();
    for (; id != kNone && far(id); id = nodes_[id].next) run.push_back(id);
    if (run.size() < 3) continue;
    // Douglas-Peucker: keep the ends, then the farthest point of each piece
    // from its chord while it is farther than the tolerance
    keep.assign(run.size(), 0);
    keep.front() = keep.back() = 1;
    stack.assign(1, {0, run.size() - 1});
    while (!stack.empty()) {
      const auto [i0, i1] = stack.back();
      stack.pop_back();
      const Vec2 a = nodes_[run[i0]].p, b = nodes_[run[i1]].p;
      const Vec2 ab = b - a;
      const double l2 = ab.squaredNorm();
      double worst = -1;
      std::size_t at = i0;
      for (std::size_t i = i0 + 1; i < i1; ++i) {
        const Vec2 ap = nodes_[run[i]].p - a;
        const double t = l2 > 0 ? std::clamp(ap.dot(ab) / l2, 0.0, 1.0) : 0.0;
        const double d2 = (ap - t * ab).squaredNorm();
        if (d2 > worst) { worst = d2; at = i; }
      }
      if (at != i0 && worst > tolerance * tolerance) {
        keep[at] = 1;
        stack.push_back({i0, at});
        stack.push_back({at, i1});
      }
    }
    // the others go: their ids are reused, their keys are not (a node that
    // was never erased keeps its key for ever in the order it replays)
    for (std::size_t i = 1; i + 1 < run.size(); ++i) {
      if (keep[i]) continue;
      const NodeId k = run[i];
      unlink(k);
      pending_free_.push_back(k);
      log_edit(k);
      ++removed;
    }
    // the kept nodes' segments (to the next kept node), once each
    for (std::size_t i = 0; i + 1 < run.size(); ++i)
      if (keep[i]) touch(run[i]);
  }
  index_->flush();
  return removed;
}

int IceEdge::index_depth() const {
  index_->flush();
  return index_->tree.m_root ? btDbvt::maxdepth(index_->tree.m_root) : 0;
}

std::size_t IceEdge::index_leaves() const { return static_cast<std::size_t>(index_->tree.m_leaves); }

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
