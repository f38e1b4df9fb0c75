#pragma once
// Empty-space skipping: bricks of 4x4x4 cells that the current classification makes fully
// transparent are passed over without sampling. The image is bitwise the same as without:
// a skipped sample is one whose opacity would have been exactly 0.
//
// Two layers, so that a change of classification costs little:
//   MinMaxBricks  per volume: each brick's intensity range (over all voxels its cells touch)
//                 and the labels present there; built once per volume.
//   EmptySpaceMap per classification: which bricks can give opacity > 0, from the ranges and
//                 the baked tables (ClassificationLut::transparent). EmptySpaceCache keeps both
//                 and rebuilds the map when the tables' transparency key changes.
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "render/volume/label_classifier.h"
#include "render/volume/volume_sampler.h"
#include "scene/label_volume.h"
#include "scene/volume.h"
#include "scene/volume_bricks.h"

namespace rvx {

// The bricks (kBrickCells per side) and their ranges are the volume's (scene/volume_bricks.h): a
// reader may have built them already (Volume::bricks), and EmptySpaceCache then takes them.

struct MinMaxBricks {
  glm::ivec3 dims{0};   // voxels
  glm::ivec3 count{0};  // bricks per axis
  // Each brick's intensity range, in the volume's own voxel type: exact, and for 8- and 16-bit
  // volumes a quarter or a half of the bytes of float (which a first frame writes into fresh
  // pages: ~1,100 page faults fewer on a 512x512x140 CT).
  VoxelStorage lo, hi;
  std::vector<std::uint32_t> label_begin;  // CSR: labels of brick b are label_values[begin[b]..begin[b+1])
  std::vector<Label> label_values;
  // What the bricks were built from, to notice a different volume: the buffers, and a
  // fingerprint of their contents (another volume can be allocated where a freed one was).
  const void* voxels = nullptr;
  const void* labels = nullptr;
  std::uint64_t fingerprint = 0;
  std::size_t brick_count() const { return std::visit([](const auto& v) { return v.size(); }, lo); }
  float lo_at(std::size_t b) const { return std::visit([b](const auto& v) { return float(v[b]); }, lo); }
  float hi_at(std::size_t b) const { return std::visit([b](const auto& v) { return float(v[b]); }, hi); }
};

MinMaxBricks build_minmax_bricks(const Volume& volume, const LabelVolume* labels);

// voxel_fingerprint of the voxels, and with labels 4,096 evenly spread labels mixed in: cheap
// enough for every frame, and different for a different volume at the same address.
std::uint64_t volume_fingerprint(const Volume& volume, const LabelVolume* labels);

struct EmptySpaceMap {
  glm::ivec3 count{0};
  // Chessboard distance, in bricks, to the nearest occupied brick (0: occupied, some sample in
  // it may be visible; capped at 255):
  // every brick within distance - 1 is empty too, so a ray can jump that whole cube at once.
  std::vector<std::uint8_t> distance;
  std::size_t empty_bricks = 0;
  // Per octant of ray directions (bit a set: the ray goes up axis a; down or along it: clear),
  // the chessboard distance to the nearest occupied brick in that octant ahead (0: occupied,
  // capped at 255): every brick of the box from b to b + sign (distance - 1) on each axis is
  // empty. A ray of that octant leaves the box by the same faces ahead as the cube of
  // `distance`, which the box contains: never a shorter skip, and a much longer one where the
  // nearest occupied brick lies behind or beside the ray (one leaving the skull, one skimming
  // the holder). Built for the octants a view needs (EmptySpaceCache::prepare_octants); empty
  // otherwise, and a ray then uses `distance`.
  std::vector<std::uint8_t> octant[8];
  // The occupied super-bricks (kSuperBricks bricks a side) on the shell of the occupied ones:
  // those with a face neighbour that is not occupied or outside the grid (index x + sx (y + sy z)
  // in super-bricks, sx, sy: super_count's). Enough to bound where a ray can first meet an occupied
  // brick (occupied_depth.h). Built on demand (EmptySpaceCache::prepare_shell).
  std::vector<std::uint32_t> shell;
  bool has_shell = false;
};

// Super-bricks of 4 bricks (16 cells) a side: coarse enough that the occupied ones on the shell
// are a few hundred to a few thousand, fine enough that a ray starts a few bricks before tissue.
inline constexpr int kSuperBrickShift = 2;
inline glm::ivec3 super_count(const glm::ivec3& bricks) {
  constexpr int n = 1 << kSuperBrickShift;
  return (bricks + (n - 1)) / n;
}
// EmptySpaceMap::shell of `m`, from its distances.
std::vector<std::uint32_t> occupied_shell(const EmptySpaceMap& m);

// The octant distances of `m` (EmptySpaceMap::octant[octant]) from its occupancy (distance 0):
// one pass from the far corner of the octant, each brick from its 7 neighbours ahead.
std::vector<std::uint8_t> octant_distances(const EmptySpaceMap& m, int octant);

// `octants` (bit o: EmptySpaceMap::octant[o]): the octant distances built with the map, side by side
// with its cube distances (the same as octant_distances of the map afterwards).
EmptySpaceMap classify_bricks(const MinMaxBricks& bricks, const ClassificationLut& lut, unsigned octants = 0);
// build_minmax_bricks(volume, nullptr) and classify_bricks(them, lut) in one pass over the voxels:
// each row of bricks is classified while its ranges are in cache, in the time the brick pass
// spends waiting for the voxels from memory. The same bricks and map as the two calls.
std::pair<MinMaxBricks, EmptySpaceMap> build_bricks_and_classify(const Volume& volume, const ClassificationLut& lut);
EmptySpaceMap classify_bricks(const MinMaxBricks& bricks, const LabelClassification& labels, unsigned octants = 0);
// The map from a volume's own bricks (Volume::bricks, the same ranges as build_minmax_bricks).
EmptySpaceMap classify_bricks(const VolumeBricks& bricks, const ClassificationLut& lut, unsigned octants = 0);

// One per render loop (e.g. the application's view): get() is called by render() before the
// tiles start and is not safe against a second render() using the same cache at the same time.
class EmptySpaceCache {
 public:
  // `labels` (with `label_classes`) when the scene is segmented, else null. A map built here
  // comes with the octant distances of `octants` (bit o: EmptySpaceMap::octant[o]), built beside
  // its cube distances; a kept map gets missing ones from prepare_octants.
  const EmptySpaceMap& get(const Volume& volume, const LabelVolume* labels, const ClassificationLut& lut,
                           const LabelClassification* label_classes, unsigned octants = 0);
  // Forgets the bricks: for voxels edited in place (the fingerprint samples 4,096 voxels, so a
  // small edit may go unnoticed).
  void invalidate() { bricks_ = {}; have_map_ = false; }
  // Builds the octant distances of the map get() returned for the octants in `mask` (bit o:
  // EmptySpaceMap::octant[o]) that it lacks, in parallel; they are kept until the map changes.
  // Returns the milliseconds spent (0 when all were there).
  double prepare_octants(unsigned mask);
  // Builds EmptySpaceMap::shell of the map get() returned when it lacks it; kept until the map
  // changes. Returns the milliseconds spent (0 when it was there).
  double prepare_shell();
  const EmptySpaceMap& map() const { return map_; }  // what get() returned last
  int brick_builds = 0;   // how often the min/max bricks were (re)built (not when the volume's were taken)
  int map_builds = 0;     // how often the occupancy was (re)computed
  int octant_builds = 0;  // how many octant distances were built
  // What the last get() spent on each (0 when it reused them).
  double last_bricks_ms = 0.0, last_map_ms = 0.0;

 private:
  MinMaxBricks bricks_;
  std::shared_ptr<const VolumeBricks> volume_bricks_;  // the volume's own bricks the map is from, if so
  EmptySpaceMap map_;
  std::uint64_t key_ = 0;
  bool have_map_ = false;
};

// One ray's constants for leaving cubes of empty bricks, per axis: the face a ray leaves a cube
// by (after its last brick when the ray goes up the axis, before its first when down) and whether
// that face is inside the volume. Set once per ray, so that a brick exit has no branch on the
// ray's direction.
struct BrickExits {
  const std::uint8_t* distance;  // the ray's octant distances (EmptySpaceMap::octant), else the cube's
  double o[3], inv_d[3];
  double margin[3];  // -margin going up the axis, +margin going down (see EmptySpaceView::exit_t)
  int ahead[3];      // 1 up the axis (the face after brick b + r), 0 down (the face of brick b - r)
  int sign[3];
  int lo[3], hi[3];  // face e is inside the volume when lo < e < hi (never for d = 0)
};

// What the per-sample loop reads.
struct EmptySpaceView {
  const std::uint8_t* distance = nullptr;
  const std::uint8_t* octant[8] = {};  // null where not built
  int cx = 0, cy = 0, cz = 0;

  std::size_t brick_of(const SampleCell& c) const {
    return (std::size_t(c.k >> kBrickShift) * std::size_t(cy) + std::size_t(c.j >> kBrickShift)) *
               std::size_t(cx) + std::size_t(c.i >> kBrickShift);
  }
  // 0: the cell's brick is occupied; else its distance (see EmptySpaceMap::distance).
  std::uint8_t distance_of(const SampleCell& c) const { return distance[brick_of(c)]; }
  bool empty(const SampleCell& c) const { return distance_of(c) != 0; }
  // The same for a ray's skips: 0 where distance_of is 0, else the distance exit_t takes for the
  // ray's octant (at least distance_of).
  std::uint8_t distance_of(const SampleCell& c, const BrickExits& e) const { return e.distance[brick_of(c)]; }

  // The exits of p(t) = o + t d (index space); inv_d: 1 / d.
  BrickExits exits(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& inv_d) const {
    constexpr double margin = 0.01;
    BrickExits e;
    const int n[3] = {cx, cy, cz};
    const int o8 = (d.x > 0.0 ? 1 : 0) | (d.y > 0.0 ? 2 : 0) | (d.z > 0.0 ? 4 : 0);
    e.distance = octant[o8] ? octant[o8] : distance;
    for (int a = 0; a < 3; ++a) {
      e.o[a] = o[a];
      e.inv_d[a] = inv_d[a];
      const bool up = d[a] > 0.0, down = d[a] < 0.0;
      e.margin[a] = up ? -margin : margin;
      e.ahead[a] = up ? 1 : 0;
      e.sign[a] = up ? 1 : -1;
      e.lo[a] = up ? std::numeric_limits<int>::min() : 0;
      e.hi[a] = up ? n[a] : down ? std::numeric_limits<int>::max() : 0;
    }
    return e;
  }

  // A ray parameter before which p(t) = o + t d stays in empty bricks (from where it is now, in
  // the empty brick of cell `c`, at distance `dist` > 0): the exit of the cube of bricks around it
  // that its distance guarantees empty (or of the box ahead of it that the distance of the ray's
  // octant guarantees: the same faces ahead), pulled in by 0.01 voxel so that float rounding of sample
  // positions never carries a skipped sample beyond it. Where the cube reaches a face of the
  // volume it extends to infinity, as the clamped sampling does.
  [[gnu::always_inline]] static double exit_t(const SampleCell& c, std::uint8_t dist, const BrickExits& e) {
    const int r = int(dist) - 1;  // empty cube: bricks b - r .. b + r
    const int b[3] = {c.i >> kBrickShift, c.j >> kBrickShift, c.k >> kBrickShift};
    double t = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const int face = b[a] + e.sign[a] * r + e.ahead[a];
      const double ta = (double(face) * kBrickCells + e.margin[a] - e.o[a]) * e.inv_d[a];
      t = (e.lo[a] < face && face < e.hi[a]) ? std::min(t, ta) : t;
    }
    return t;
  }
};

inline EmptySpaceView view_of(const EmptySpaceMap& m) {
  EmptySpaceView v;
  v.distance = m.distance.data();
  for (int o = 0; o < 8; ++o) v.octant[o] = m.octant[o].empty() ? nullptr : m.octant[o].data();
  v.cx = m.count.x, v.cy = m.count.y, v.cz = m.count.z;
  return v;
}

}  // namespace rvx
