#include "io/mask_surface.h"

#include <itkBinaryMask3DMeshSource.h>
#include <itkImage.h>
#include <itkMesh.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Smoother/JacobiLaplaceSmootherT.hh>

#include <algorithm>

namespace rvx {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using MaskImage = itk::Image<unsigned char, 3>;

OMesh to_openmesh(const TriangleMesh& m) {
  OMesh om;
  std::vector<OMesh::VertexHandle> vh;
  vh.reserve(m.vertices.size());
  for (const auto& v : m.vertices) vh.push_back(om.add_vertex(OMesh::Point(v.x, v.y, v.z)));
  // Faces OpenMesh cannot add (non-manifold configurations) are left out.
  for (const auto& t : m.triangles) om.add_face(vh[t.x], vh[t.y], vh[t.z]);
  return om;
}

TriangleMesh from_openmesh(OMesh& om, const TriangleMesh& like) {
  om.garbage_collection();
  TriangleMesh m;
  m.name = like.name;
  m.rgba = like.rgba;
  m.transform = like.transform;
  m.vertices.reserve(om.n_vertices());
  for (const auto& v : om.vertices()) {
    const auto p = om.point(v);
    m.vertices.push_back({p[0], p[1], p[2]});
  }
  m.triangles.reserve(om.n_faces());
  for (const auto& f : om.faces()) {
    // Walk the face's three halfedges (a circulator can loop forever on damaged topology).
    auto h = om.halfedge_handle(f);
    glm::uvec3 t;
    for (int i = 0; i < 3; ++i, h = om.next_halfedge_handle(h)) t[i] = unsigned(om.to_vertex_handle(h).idx());
    if (om.next_halfedge_handle(h) != om.next_halfedge_handle(om.halfedge_handle(f))) continue;
    m.triangles.push_back(t);
  }
  return m;
}

}  // namespace

Result<TriangleMesh> mask_surface(const VolumeGeometry& grid, const std::vector<std::uint8_t>& inside,
                                  const std::string& name, const MaskSurfaceOptions& options) {
  if (inside.size() != grid.voxel_count() || grid.voxel_count() == 0)
    return Error{"mask '" + name + "' does not match its grid"};
  if (std::none_of(inside.begin(), inside.end(), [](std::uint8_t v) { return v != 0; }))
    return Error{"mask '" + name + "' is empty"};
  TriangleMesh out;
  out.name = name;
  try {
    // In padded index space (origin 0, unit spacing): index p is grid index p - 1.
    auto image = MaskImage::New();
    MaskImage::SizeType size;
    for (int a = 0; a < 3; ++a) size[a] = itk::SizeValueType(grid.dims[a] + 2);
    image->SetRegions(MaskImage::RegionType(size));
    image->Allocate();
    image->FillBuffer(0);
    unsigned char* dst = image->GetBufferPointer();
    const std::size_t px = std::size_t(grid.dims.x) + 2, py = std::size_t(grid.dims.y) + 2;
    for (int k = 0; k < grid.dims.z; ++k)
      for (int j = 0; j < grid.dims.y; ++j) {
        const std::uint8_t* row = inside.data() + grid.linear_index(0, j, k);
        unsigned char* to = dst + ((std::size_t(k) + 1) * py + std::size_t(j) + 1) * px + 1;
        for (int i = 0; i < grid.dims.x; ++i) to[i] = row[i] ? 1 : 0;
      }
    using ItkMesh = itk::Mesh<double, 3>;
    auto mesher = itk::BinaryMask3DMeshSource<MaskImage, ItkMesh>::New();
    mesher->SetInput(image);
    mesher->SetObjectValue(1);
    mesher->Update();
    ItkMesh::Pointer mesh = mesher->GetOutput();
    const glm::dmat4 to_world = grid.index_to_world_matrix();
    std::vector<unsigned> remap(mesh->GetNumberOfPoints(), ~0u);
    out.vertices.reserve(mesh->GetNumberOfPoints());
    for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it) {
      const auto p = it.Value();
      remap[it.Index()] = unsigned(out.vertices.size());
      out.vertices.push_back(glm::vec3(to_world * glm::dvec4(p[0] - 1.0, p[1] - 1.0, p[2] - 1.0, 1.0)));
    }
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it) {
      const auto* cell = it.Value();
      if (cell->GetNumberOfPoints() != 3) continue;
      const auto* ids = cell->GetPointIds();
      const glm::uvec3 t(remap[ids[0]], remap[ids[1]], remap[ids[2]]);
      if (t.x == t.y || t.y == t.z || t.x == t.z) continue;
      out.triangles.push_back(t);
    }
  } catch (const itk::ExceptionObject& e) {
    return Error{"mask '" + name + "': surface extraction failed (" + std::string(e.GetDescription()) + ")"};
  }
  if (out.triangles.empty()) return Error{"mask '" + name + "' gives no surface"};
  if (options.smoothing_iterations > 0) {
    OMesh om = to_openmesh(out);
    OpenMesh::Smoother::JacobiLaplaceSmootherT<OMesh> smoother(om);
    smoother.initialize(OpenMesh::Smoother::SmootherT<OMesh>::Tangential_and_Normal,
                        OpenMesh::Smoother::SmootherT<OMesh>::C0);
    smoother.smooth(unsigned(options.smoothing_iterations));
    out = from_openmesh(om, out);
  }
  if (options.max_faces > 0 && out.triangles.size() > options.max_faces) return decimate_mesh(out, options.max_faces);
  return out;
}

Result<TriangleMesh> decimate_mesh(const TriangleMesh& mesh, std::size_t target_faces) {
  OMesh om = to_openmesh(mesh);
  if (om.n_faces() == 0) return Error{"mesh '" + mesh.name + "' has no usable faces"};
  if (om.n_faces() > target_faces) {
    // Quadric error orders the collapses; the normal-flipping constraint refuses collapses that
    // fold faces over (which would leave zero-area slivers and inner folds).
    om.request_face_normals();
    om.update_face_normals();
    OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle no_flip;
    decimater.add(quadric);
    decimater.add(no_flip);
    decimater.module(quadric).unset_max_err();
    decimater.module(no_flip).set_max_normal_deviation(60.0);
    decimater.initialize();
    decimater.decimate_to_faces(0, target_faces);
    // While the decimater lives: it holds the status flags that mark the collapsed elements.
    om.garbage_collection();
  }
  return from_openmesh(om, mesh);
}

}  // namespace rvx
