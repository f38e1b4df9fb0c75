#include "render/surface/prepared_faces.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <utility>

namespace rvx {

namespace {

// Spreads the low 10 bits of v over every third bit.
std::uint32_t spread_bits_3(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

// Sorts keys (30-bit Morton code << 32 | face index, generated in index order) by code, ties
// by index: three stable counting passes over 10 bits of the code each. A comparison sort of a
// million keys spent most of prepare_faces; these passes read and write the keys six times.
void sort_by_code(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& scratch) {
  scratch.resize(keys.size());
  for (int shift = 32; shift < 62; shift += 10) {
    std::uint32_t count[1025] = {};
    for (const std::uint64_t k : keys) ++count[((k >> shift) & 1023u) + 1];
    for (int b = 0; b < 1024; ++b) count[b + 1] += count[b];
    for (const std::uint64_t k : keys) scratch[count[(k >> shift) & 1023u]++] = k;
    keys.swap(scratch);
  }
}

}  // namespace

PreparedFaces prepare_faces(const std::vector<TriangleMesh>& meshes) {
  PreparedFaces out;
  std::size_t total = 0;
  for (const auto& m : meshes) total += m.triangles.size();
  out.faces.resize(total);
  out.world_positions.resize(3 * total);
  out.mesh_of_face.resize(total);
  out.source_face.resize(total);
  std::size_t vertices = 0;
  for (const auto& m : meshes) vertices += m.vertices.size();
  out.world_vertices.resize(vertices);
  out.vertex_index.resize(total);
  std::vector<glm::dvec3> world;
  std::vector<std::uint64_t> order, scratch;
  std::vector<std::uint32_t> renumbered;
  std::size_t first = 0, first_vertex = 0;
  for (std::uint32_t mi = 0; mi < meshes.size();
       first += meshes[mi].triangles.size(), first_vertex += meshes[mi].vertices.size(), ++mi) {
    out.first_face.push_back(std::uint32_t(first));
    const TriangleMesh& mesh = meshes[mi];
    const std::size_t nv = mesh.vertices.size(), nf = mesh.triangles.size();
    // World vertices once per vertex, in parallel (a million-face mesh is re-prepared per frame).
    world.resize(nv);
    const bool identity = mesh.transform == glm::dmat4(1.0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v != r.end(); ++v)
        world[v] = identity ? glm::dvec3(mesh.vertices[v])
                            : glm::dvec3(mesh.transform * glm::dvec4(glm::dvec3(mesh.vertices[v]), 1.0));
    });
    using Box = std::pair<glm::dvec3, glm::dvec3>;
    const Box box = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, nv, 4096), Box{glm::dvec3(1e300), glm::dvec3(-1e300)},
        [&](const tbb::blocked_range<std::size_t>& r, Box b) {
          for (std::size_t v = r.begin(); v != r.end(); ++v) {
            b.first = glm::min(b.first, world[v]);
            b.second = glm::max(b.second, world[v]);
          }
          return b;
        },
        [](Box a, const Box& b) { return Box{glm::min(a.first, b.first), glm::max(a.second, b.second)}; });
    out.mesh_lo.push_back(box.first);
    out.mesh_hi.push_back(box.second);

    // The faces in Morton order of their centroids (10 bits per axis over the mesh's box), ties by
    // index: faces near each other in space lie near each other in memory, so the face tests of
    // neighbouring rays and a frame's projection read memory that is already cached. In the
    // order a mesh file or a subdivision gives, the 1M-face head spent a third of its tracing
    // time waiting for face loads.
    order.resize(nf);
    const glm::dvec3 extent = glm::max(box.second - box.first, glm::dvec3(1e-30));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const glm::dvec3 q = glm::clamp((world[tri.x] + world[tri.y] + world[tri.z]) / 3.0 - box.first, 0.0, 1e300) /
                             extent * 1023.0;
        const std::uint32_t code = spread_bits_3(std::uint32_t(q.x)) | (spread_bits_3(std::uint32_t(q.y)) << 1) |
                                   (spread_bits_3(std::uint32_t(q.z)) << 2);
        order[t] = (std::uint64_t(code) << 32) | std::uint64_t(t);
      }
    });
    sort_by_code(order, scratch);
    // Vertices renumbered in order of first use by the sorted faces (unused ones last), for the
    // same reason.
    constexpr std::uint32_t unset = 0xffffffffu;
    renumbered.assign(nv, unset);
    std::uint32_t next = 0;
    for (const std::uint64_t key : order) {
      const glm::uvec3 tri = mesh.triangles[std::size_t(key & 0xffffffffu)];
      for (int c = 0; c < 3; ++c)
        if (renumbered[tri[c]] == unset) renumbered[tri[c]] = next++;
    }
    for (auto& r : renumbered)
      if (r == unset) r = next++;
    for (std::size_t v = 0; v < nv; ++v) out.world_vertices[first_vertex + renumbered[v]] = glm::vec3(world[v]);

    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        const std::uint32_t t = std::uint32_t(order[k] & 0xffffffffu);
        const glm::uvec3 tri = mesh.triangles[t];
        const std::size_t fi = first + k;
        out.faces[fi] = prepare_badouel(world[tri.x], world[tri.y], world[tri.z]);
        out.world_positions[3 * fi] = glm::vec3(world[tri.x]);
        out.world_positions[3 * fi + 1] = glm::vec3(world[tri.y]);
        out.world_positions[3 * fi + 2] = glm::vec3(world[tri.z]);
        out.mesh_of_face[fi] = mi;
        out.source_face[fi] = t;
        out.vertex_index[fi] = glm::uvec3(renumbered[tri.x], renumbered[tri.y], renumbered[tri.z]) +
                               glm::uvec3(unsigned(first_vertex));
      }
    });
  }
  out.first_face.push_back(std::uint32_t(out.faces.size()));
  return out;
}

}  // namespace rvx
