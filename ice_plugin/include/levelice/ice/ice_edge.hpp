// The boundary of intact ice (MODEL.md §3): a polyline of ice nodes in the
// earth frame E with intact ice on its LEFT (seen from above, walking from
// head to tail).  Initially a straight line across the ship's track; as the
// ship advances it becomes the cusped edge ahead of the bow and the walls of
// the broken channel.
//
// Storage: a pool of nodes linked prev/next (insertion and removal are O(1),
// ids stay valid while a node lives; freed ids are reused only after
// release_freed()).  The broadphase index is a Bullet btDbvt (the only Bullet
// type in the ice module, kept behind this interface) whose leaves are
// chunks of up to 64 consecutive segments (node -> next), boxed together:
// consecutive segments are neighbours in space, so the tree has ~1/32 of the
// leaves a tree of single segments would have and changes only when a
// chunk's box must grow or a chunk splits; a query tests the segments of the
// chunks it meets.  The ice near the hull is found in O(log n + k) however
// long the channel behind the ship grows.  Each chunk counts its segments
// longer than 1.5 spacing, so refine() looks only into chunks that have some.
// A chunk whose box must grow keeps the grown box aside until the tree is
// next read (a query, refine(), forget_far(), release_freed()): a break's
// erasures and insertions move each leaf once, not at every edit.
//
// Order keys: every node carries a key, the id the pool would have given it
// had no node ever been forgotten (forget_far()); orders that results
// depend on (contact zones, refinement) follow keys, so forgetting far ice
// and recycling its ids never changes a result near the ship.
//
// Long segments are allowed: a straight edge is kept as a few long segments
// and refined to the spacing Delta only where the hull comes near
// (refine()), on a grid of multiples of Delta from the segment's start, so
// that refinement does not depend on when it happens.
#pragma once

#include "levelice/ice/geometry.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace levelice {

class IceEdge {
 public:
  using NodeId = std::uint32_t;
  static constexpr NodeId kNone = 0xffffffffu;

  /// A straight edge from `from` to `to` (intact ice on the left of
  /// from -> to), with node spacing `spacing` (m) used by refine().
  IceEdge(const Vec2& from, const Vec2& to, double spacing);
  /// A polyline (ice on its left), at least 2 points.
  IceEdge(const std::vector<Vec2>& points, double spacing);
  IceEdge(IceEdge&&) noexcept;
  IceEdge& operator=(IceEdge&&) noexcept;
  IceEdge(const IceEdge&);
  IceEdge& operator=(const IceEdge&);
  ~IceEdge();

  double spacing() const { return spacing_; }
  NodeId head() const { return head_; }
  NodeId tail() const { return tail_; }
  std::size_t node_count() const { return live_; }
  /// Capacity of the node pool (ids are < this).
  std::size_t pool_size() const { return nodes_.size(); }
  bool alive(NodeId id) const { return id < nodes_.size() && nodes_[id].alive; }
  /// Order key of a live node (see the file comment): a < b in key order
  /// where the edge's results depend on an order of nodes.
  std::uint64_t key(NodeId id) const { return nodes_[id].key; }
  const Vec2& position(NodeId id) const { return nodes_[id].p; }
  NodeId next(NodeId id) const { return nodes_[id].next; }
  NodeId prev(NodeId id) const { return nodes_[id].prev; }

  /// Calls f(id) for every node whose outgoing segment (id -> next(id)) has a
  /// bounding box overlapping `box` (a conservative test: broadphase).
  void query_segments(const Box2& box, const std::function<void(NodeId)>& f) const;
  /// Same, into a caller's buffer (sorted by key for a deterministic order).
  void query_segments(const Box2& box, std::vector<NodeId>& out) const;
  /// Same, in the tree's order (for callers that do not depend on it).
  void query_segments_unsorted(const Box2& box, std::vector<NodeId>& out) const;

  /// Subdivides every segment longer than 1.5 spacing where it runs through
  /// `box`, at multiples of the spacing from the segment's start.
  /// Returns the number of nodes added.  Only the chunks with long segments
  /// are looked into.
  std::size_t refine(const Box2& box);

  /// Forgets detail of the ice far away (memory that does not grow with the
  /// length of the channel): every run of consecutive nodes farther than
  /// `keep_distance` (m) from `centre_E` is simplified (Douglas-Peucker,
  /// `tolerance` m; the run's end nodes, the head and the tail stay).  The
  /// ice nearer than keep_distance is untouched.  Returns the nodes removed.
  std::size_t forget_far(const Vec2& centre_E, double keep_distance, double tolerance);

  // -- edit log (for caches that follow the edge, e.g. ContactCache) -----
  /// Ids of the nodes inserted, moved or erased, in order, repeats included:
  /// edit number k (counted from 0 since construction) is
  /// edit_log()[k - edit_log_start()], for edit_log_start() <= k < edit_count().
  /// The log is emptied by clear_edit_log(), and drops its oldest half by
  /// itself past 65536 entries; a follower that finds edits it has not seen
  /// dropped must start again from the whole edge.
  const std::vector<NodeId>& edit_log() const { return edits_; }
  std::uint64_t edit_count() const { return edit_count_; }
  std::uint64_t edit_log_start() const { return edit_count_ - edits_.size(); }
  /// Names this edge's history: a new one for every edge made or copied (a
  /// move carries it).  With edit_count() it names the edge's state, for
  /// memos of answers that depend on the whole edge.
  std::uint64_t uid() const { return uid_; }
  void clear_edit_log() { edits_.clear(); }

  // -- editing (used by the break/clear commit) --------------------------
  NodeId insert_after(NodeId id, const Vec2& p);
  /// Inserts pts[0 .. n) after id, in order: insert_after(id, pts[0]), then
  /// after each new node (the same nodes, ids, keys and edit log).  Each new
  /// segment is boxed once, not also the one to id's old next that the next
  /// insertion replaces.  Returns the last new node (id when n == 0).
  NodeId insert_run_after(NodeId id, const Vec2* pts, std::size_t n);
  /// Removes a node that is neither head nor tail; its id becomes free after
  /// release_freed().
  void erase(NodeId id);
  /// erase() of each of ids in order (the same list, freed ids, keys and
  /// edit log).  The segment left before a run of consecutive erased nodes
  /// is boxed once, when the whole run is gone.
  void erase_nodes(const std::vector<NodeId>& ids);
  void move(NodeId id, const Vec2& p);
  void release_freed();

  /// Depth of the broadphase tree and its number of leaves (chunks), for
  /// diagnostics: queries cost O(depth + found).
  int index_depth() const;
  std::size_t index_leaves() const;

  /// All node positions from head to tail.
  std::vector<Vec2> polyline() const;
  /// Total length of the polyline, m.
  double length() const;

 private:
  struct Node {
    Vec2 p;
    NodeId prev = kNone, next = kNone;
    std::uint32_t chunk = kNone;   // the chunk holding this node and its segment
    bool alive = false;
    bool is_long = false;          // its segment is longer than 1.5 spacing
    std::uint64_t key = 0;
  };
  struct Index;  // the btDbvt trees and the chunks, hidden from users of the header
  NodeId alloc(const Vec2& p);
  NodeId insert_one(NodeId id, const Vec2& p, bool touch_new);
  void erase_one(NodeId id, bool touch_prev);
  void free_node(NodeId id, bool keep_key_for_reuse);
  void touch(NodeId id);         // segment id -> next(id) changed
  void unlink(NodeId id);        // out of the list and its chunk
  void log_edit(NodeId id);
  void build(const std::vector<Vec2>& points);
  void build_index();

  double spacing_;
  std::vector<Node> nodes_;
  std::vector<NodeId> free_, pending_free_;        // ids
  std::vector<std::uint64_t> key_free_, key_pending_;  // keys, as ids were before forgetting
  std::uint64_t next_key_ = 0;
  NodeId head_ = kNone, tail_ = kNone;
  std::size_t live_ = 0;
  std::unique_ptr<Index> index_;
  std::vector<NodeId> edits_;
  std::uint64_t edit_count_ = 0;
  std::uint64_t uid_ = new_uid();
  static std::uint64_t new_uid();
};

}  // namespace levelice
