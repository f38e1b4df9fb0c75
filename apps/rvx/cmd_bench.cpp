#include <iostream>

#include "bench/head_mesh.h"
#include "bench/paper_bench.h"
#include "bench/paper_scene.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "bench_flags.h"
#include "commands.h"

namespace rvx::cmd {

int bench(const Args& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << "usage: rvx bench paper [--json FILE.json] [--quick] [--threads N] [--data DIR]\n"
                 "       rvx bench paper --head-mesh OUT.off|.ply|.stl|.obj [--data DIR]\n"
                 "       rvx bench stability [--json FILE.json] [--quick] [--threads N]\n"
                 "  paper   the seed paper's Tables 1 and 2 on the Colin27 brain and head, and beyond\n"
                 "  stability  the cases that break ray casters, counted per method and test (see --help)\n"
                 "       rvx bench peers [--json FILE.json] [--quick] [--threads N] [--data DIR]\n"
                 "  peers   one-time work, first frames, VTK's CPU ray caster side by side (where\n"
                 "          packaging/install-bench-peers.sh installed it), CT targets, cost growth\n"
                 "       rvx bench beams [--json FILE.json] [--quick] [--threads N] [--rounds N]\n"
                 "  beams   radiotherapy beams' cost: a CT-sized head with 0, 1, 4, 9 highlighted beams and a\n"
                 "          60-leaf-pair MLC beam, interleaved (see rvx bench beams --help)\n"
                 "  --quick    paper sizes only, fewer repetitions (under a minute)\n"
                 "  --data     folder with ch2.nii.gz and ch2bet.nii.gz (default /usr/share/mricron/templates)\n"
                 "  --head-mesh  write the paper scene's 9,184-face head surface (LPS mm) and stop: to open\n"
                 "             the paper scene in rendervox or rvx render with ch2bet.nii.gz\n"
                 "Generated head meshes are cached in $RVX_CACHE_DIR, $XDG_CACHE_HOME/rendervox or\n"
                 "~/.cache/rendervox.\n";
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "stability") return bench_stability(args);
  if (args[0] == "peers") return bench_peers(args);
  if (args[0] == "beams") return bench_beams(args);
  if (args[0] != "paper") return fail("bench: unknown benchmark '" + args[0] + "' (see rvx bench --help)");
  BenchFlags flags;
  std::string head_mesh_path;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--head-mesh" && i + 1 < args.size()) {
      head_mesh_path = args[++i];
      continue;
    }
    const BenchFlag parsed = parse_bench_flag(args, i, flags, /*takes_data=*/true);
    if (parsed == BenchFlag::invalid) return 1;
    if (parsed == BenchFlag::other) return fail("bench paper: unknown or incomplete option '" + args[i] + "'");
  }
  if (!head_mesh_path.empty()) {
    static constexpr const char* kMeshExtensions[] = {"off", "ply", "stl", "obj"};
    if (auto bad = check_output_path(head_mesh_path, kMeshExtensions); !bad.empty())
      return fail("bench paper: --head-mesh " + bad);
    const std::string dir = flags.data_dir.empty() ? PaperBenchOptions{}.data_dir : flags.data_dir;
    auto heads = cached_head_meshes(dir + "/ch2.nii.gz", HeadMeshParams{}, {kPaperHeadFaces});
    if (!heads) return fail(heads.error());
    TriangleMesh head = std::move(heads->front());
    // Written in LPS mm: the placement baked into the vertices.
    const auto world = head.world_vertices();
    for (std::size_t v = 0; v < world.size(); ++v) head.vertices[v] = glm::vec3(world[v]);
    head.transform = glm::dmat4(1.0);
    if (auto written = write_mesh_file(head_mesh_path, head); !written) return fail(written.error());
    std::cout << "wrote " << head_mesh_path << " (" << head.triangles.size() << " faces, LPS mm)\n";
    return 0;
  }
  PaperBenchOptions opt;
  opt.quick = flags.quick;
  opt.threads = flags.threads;
  if (!flags.data_dir.empty()) opt.data_dir = flags.data_dir;
  auto result = run_paper_bench(opt, std::cout, std::cerr);
  if (!result) return fail(result.error());
  return write_bench_json(flags, *result);
}

}  // namespace rvx::cmd
