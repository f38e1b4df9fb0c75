#!/usr/bin/env python3
"""The include rules of docs/architecture.md, checked on the source tree.

Every #include of every C++ file is classified (project header by its room, or a third-party
library by its path) and checked against what the file's room may include. The public headers a
client (the application) sees are checked transitively: nothing they pull in may be a renderer
internal, SIMD or TBB. Prints one line per violation and exits 1 when there is any.
"""
import re
import sys
from pathlib import Path

ROOT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)

# Include roots: a quoted include "room/file.h" resolves against these, in order.
INCLUDE_ROOTS = [ROOT / "libs", ROOT, ROOT / "apps/rvx", ROOT / "tests"]

# Third-party libraries by the path of their headers.
THIRD_PARTY = [
    ("qt", re.compile(r"^(Q[A-Za-z]+|Qt[A-Za-z]*/.*|q[a-z]+\.h)$")),
    ("itk", re.compile(r"^(itk|vnl|vcl|gdcm)[A-Za-z0-9_]*\.(h|hxx|txx)$")),
    ("dcmtk", re.compile(r"^dcmtk/")),
    ("openmesh", re.compile(r"^OpenMesh/")),
    ("png", re.compile(r"^(png|zlib)\.h$")),
    ("json", re.compile(r"^nlohmann/")),
    ("embree", re.compile(r"^embree\d/")),
    ("vtk", re.compile(r"^vtk")),
    ("benchmark", re.compile(r"^benchmark/")),
    ("gtest", re.compile(r"^(gtest|gmock)/")),
    ("tbb", re.compile(r"^(tbb|oneapi)/")),
    ("simd", re.compile(r"^(emmintrin|xmmintrin|pmmintrin|smmintrin|immintrin|x86intrin)\.h$")),
    ("glm", re.compile(r"^glm/")),
]

# The renderer's public API: what clients outside libs/render may include.
RENDER_PUBLIC = {
    "render/caster.h", "render/image.h", "render/stats.h", "render/tiles.h", "render/pixel_rect.h",
    "render/frame_cache.h", "render/timing.h", "render/surface/methods.h",
    "render/surface/prepared_faces.h", "render/surface/intersect.h",
}


def room_of(path: Path) -> str:
    rel = path.relative_to(ROOT).as_posix()
    for prefix, room in [
        ("libs/scene/", "scene"), ("libs/render/surface/", "render/surface"),
        ("libs/render/volume/", "render/volume"), ("libs/render/", "render"), ("libs/cli/", "cli"),
        ("io/", "io"), ("gui/", "gui"), ("apps/rvx/bench/", "bench"), ("apps/", "apps"),
        ("tests/", "tests"),
    ]:
        if rel.startswith(prefix):
            return room
    return "other"


def resolve(name: str, including: Path):
    for base in [including.parent] + INCLUDE_ROOTS:
        p = base / name
        if p.is_file():
            return p.resolve()
    return None


def classify(kind: str, name: str, including: Path):
    """('project', room, path) or ('lib', library, None) or ('std', None, None)."""
    if kind == '"':
        p = resolve(name, including)
        if p is not None and ROOT in p.parents:
            return ("project", room_of(p), p)
    for lib, pattern in THIRD_PARTY:
        if pattern.search(name):
            return ("lib", lib, None)
    return ("std", None, None)


def project_name(p: Path) -> str:
    """The include name of a project header ("render/caster.h")."""
    for base in INCLUDE_ROOTS:
        try:
            return p.relative_to(base.resolve()).as_posix()
        except ValueError:
            continue
    return p.as_posix()


# Per room: project rooms it may include, libraries it may include (None: any).
RULES = {
    "scene": ({"scene"}, {"glm", "simd"}),
    "render": ({"scene", "render", "render/surface", "render/volume"}, {"glm", "tbb", "simd"}),
    "render/surface": ({"scene", "render", "render/surface"}, {"glm", "tbb", "simd"}),
    "render/volume": ({"scene", "render", "render/surface", "render/volume"}, {"glm", "tbb", "simd"}),
    "cli": ({"scene", "render", "cli"}, {"glm"}),
    "io": ({"scene", "io"}, {"glm", "itk", "dcmtk", "openmesh", "png", "json"}),
    "gui": ({"scene", "render", "render/surface", "cli", "io", "gui"}, {"glm", "qt"}),
    "bench": ({"scene", "render", "render/surface", "render/volume", "cli", "io", "bench"}, None),
    "apps": ({"scene", "render", "render/surface", "render/volume", "cli", "io", "gui", "bench", "apps"}, None),
    "tests": (None, None),
}
# Room-specific refinements: (room, predicate on the include name, why).
EXTRA = [
    ("render/surface", lambda n: n.startswith("render/") and not n.startswith("render/surface/")
     and n not in {"render/pixel_rect.h", "render/timing.h"},
     "the surface half includes no other part of the renderer"),
    ("render/volume", lambda n: n.startswith("render/") and not n.startswith("render/volume/")
     and n not in {"render/surface/hits.h", "render/timing.h"},
     "the volume half needs only the hit list from the surface half"),
    ("cli", lambda n: n.startswith("render/") and n not in RENDER_PUBLIC,
     "the command line uses the renderer's public API only"),
    ("gui", lambda n: n.startswith("render/") and n not in RENDER_PUBLIC,
     "the application uses the renderer's public API only"),
]


def sources():
    for top in ["libs", "io", "gui", "apps", "tests"]:
        for p in sorted((ROOT / top).rglob("*")):
            if p.suffix in {".h", ".hpp", ".cpp", ".cc"} and "build" not in p.relative_to(ROOT).parts[:1]:
                yield p.resolve()


def includes_of(p: Path):
    return INCLUDE.findall(p.read_text(errors="replace"))


def main() -> int:
    problems = []
    for src in sources():
        room = room_of(src)
        allowed_rooms, allowed_libs = RULES.get(room, (None, None))
        for kind, name in includes_of(src):
            what, target, path = classify(kind, name, src)
            rel = src.relative_to(ROOT).as_posix()
            if what == "project":
                if allowed_rooms is not None and target not in allowed_rooms:
                    problems.append(f"{rel}: includes {name} ({target}); {room} may include {sorted(allowed_rooms)}")
                inc = project_name(path)
                for r, bad, why in EXTRA:
                    if r == room and bad(inc):
                        problems.append(f"{rel}: includes {inc}: {why}")
            elif what == "lib" and allowed_libs is not None and target not in allowed_libs:
                problems.append(f"{rel}: includes <{name}> ({target}); {room} may use {sorted(allowed_libs)}")

    # The public headers, transitively: no renderer internals, no SIMD, no TBB reach a client.
    for public in sorted(RENDER_PUBLIC):
        start = (ROOT / "libs" / public).resolve()
        seen, todo = set(), [start]
        while todo:
            p = todo.pop()
            if p in seen:
                continue
            seen.add(p)
            for kind, name in includes_of(p):
                what, target, path = classify(kind, name, p)
                if what == "project":
                    inc = project_name(path)
                    if inc.startswith("render/") and inc not in RENDER_PUBLIC:
                        problems.append(f"libs/{public}: pulls in the internal {inc} (through {project_name(p)})")
                    todo.append(path)
                elif what == "lib" and target in {"tbb", "simd"}:
                    problems.append(f"libs/{public}: pulls in <{name}> (through {project_name(p)})")

    for line in problems:
        print(line)
    if problems:
        print(f"{len(problems)} include rule violation(s); see docs/architecture.md")
        return 1
    print("include rules: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
