#pragma once
// The choices a client makes about surfaces: how a ray finds the faces it may cross (the seed
// paper's three methods, identical in their hits) and which ray-triangle test decides.
namespace rvx {

enum class SurfaceMethod { brute, rects, grid };
const char* to_string(SurfaceMethod method);

enum class IntersectTest { badouel, watertight };
const char* to_string(IntersectTest test);

}  // namespace rvx
