#include "core/broad_phase.h"

#include <BulletCollision/BroadphaseCollision/btDbvt.h>

#include <algorithm>

namespace sfrscc::core {

namespace {

// Bullet is single precision here (one precision for headers and libraries): widen each AABB
// by a few float ulps at our scales so that rounding never drops a real overlap.
constexpr double kFloatPad_m = 1e-6;

btVector3 to_bt(const Vec3& v, double pad) {
  return btVector3(btScalar(v.x() + pad), btScalar(v.y() + pad), btScalar(v.z() + pad));
}

}  // namespace

// Bullet's dynamic AABB tree (btDbvt, the tree inside btDbvtBroadphase) used directly: the
// world moves every proxy at each Verlet rebuild and wants all overlaps at that instant, which
// is a tree self-collision (btDbvt::collideTT(root, root)). btDbvtBroadphase would add each
// overlap to its hashed pair cache and remove stale ones lazily; that cache was measured at
// 7 % of a C1 cast (btHashedOverlappingPairCache::internalAddPair) for nothing we use.
struct BroadPhase::Impl {
  btDbvt tree;
  std::vector<uint64_t> tags;
  std::vector<std::pair<Vec3, Vec3>> boxes;
  bool dirty = true;

  // Collects leaf pairs; members of one fibre never interact, so such chunk pairs are dropped.
  struct Collector : btDbvt::ICollide {
    const Impl* self = nullptr;
    std::vector<std::pair<uint64_t, uint64_t>>* out = nullptr;
    void Process(const btDbvtNode* na, const btDbvtNode* nb) override {
      uint64_t a = self->tags[reinterpret_cast<uintptr_t>(na->data)];
      uint64_t b = self->tags[reinterpret_cast<uintptr_t>(nb->data)];
      if (ProxyTag::is_fibre(a) && ProxyTag::is_fibre(b) && ProxyTag::body(a) == ProxyTag::body(b)) return;
      if (a > b) std::swap(a, b);
      out->emplace_back(a, b);
    }
  };

  btDbvtVolume volume(size_t h) const {
    return btDbvtVolume::FromMM(to_bt(boxes[h].first, -kFloatPad_m), to_bt(boxes[h].second, kFloatPad_m));
  }

  // Every proxy moved since the last query (the world moves all of them at a rebuild): the
  // tree is built again by insertion, O(N log N). Measured on a C1 cast restart (1 thread):
  // 117 steps/s, against 101 with an optimizeTopDown pass after the inserts; updating each
  // leaf in place (remove + reinsert) was no faster on the c1fibres bench case.
  void rebuild_tree() {
    tree.clear();
    for (size_t h = 0; h < boxes.size(); ++h) tree.insert(volume(h), reinterpret_cast<void*>(uintptr_t(h)));
    dirty = false;
  }
};

BroadPhase::BroadPhase() : impl_(std::make_unique<Impl>()) {}

BroadPhase::~BroadPhase() = default;

int BroadPhase::add_proxy(uint64_t tag, const Vec3& mn, const Vec3& mx) {
  impl_->tags.push_back(tag);
  impl_->boxes.emplace_back(mn, mx);
  impl_->dirty = true;
  return static_cast<int>(impl_->boxes.size()) - 1;
}

void BroadPhase::set_aabb(int h, const Vec3& mn, const Vec3& mx) {
  impl_->boxes[h] = {mn, mx};
  impl_->dirty = true;
}

int BroadPhase::proxy_count() const { return static_cast<int>(impl_->boxes.size()); }

void BroadPhase::find_pairs(std::vector<std::pair<uint64_t, uint64_t>>& out) {
  if (impl_->dirty) impl_->rebuild_tree();
  out.clear();
  Impl::Collector collector;
  collector.self = impl_.get();
  collector.out = &out;
  // The order follows the tree's shape (its history); World sorts the sphere pairs it derives.
  impl_->tree.collideTT(impl_->tree.m_root, impl_->tree.m_root, collector);
}

}  // namespace sfrscc::core
