#include "render/frame_cache.h"

#include "render/frame_cache_parts.h"

namespace rvx {

FrameCache::FrameCache() : parts_(std::make_unique<Parts>()) {}
FrameCache::~FrameCache() = default;
FrameCache::FrameCache(FrameCache&&) noexcept = default;
FrameCache& FrameCache::operator=(FrameCache&&) noexcept = default;

void FrameCache::invalidate_volume() { parts_->empty_space.invalidate(); }
int FrameCache::brick_builds() const { return parts_->empty_space.brick_builds; }
int FrameCache::occupancy_builds() const { return parts_->empty_space.map_builds; }
int FrameCache::octant_builds() const { return parts_->empty_space.octant_builds; }

}  // namespace rvx
