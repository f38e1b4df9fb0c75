// rvx chart speed-accuracy: the speed-accuracy study (bench/speed_accuracy) on the paper scene,
// the CT-like demo and the generated head CT, written as SVG and CSV. Argument handling and file
// writing only.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "bench/ct_phantom.h"
#include "bench/paper_scene.h"
#include "cli/options.h"
#include "cli/parse.h"
#include "bench/speed_accuracy.h"
#include "bench/vtk_peer.h"
#include "scene/demo_scene.h"

namespace rvx::cmd {
namespace {

const char* kUsage =
    "usage: rvx chart speed-accuracy -o FILE.svg [options]\n"
    "Renders each scene with steps 4, 2, 1, 1/2, 1/4 voxel, opacity correction on/off, empty-space\n"
    "skipping on/off and ERT 1.0/0.99/0.9, and with pre-integrated or adaptive classification and a\n"
    "fixed sampling phase, times each (median of --repeat), compares it with a reference at 1/16 voxel\n"
    "(RMSE, max error, rings: the error neighbouring pixels share) and writes the chart (FILE.svg)\n"
    "and the table (FILE.csv beside it). VTK's CPU ray caster joins as points on scenes without meshes when its peer is\n"
    "installed (packaging/install-bench-peers.sh).\n\n"
    "  -o FILE.svg          output chart; FILE.csv is written next to it\n"
    "  --scenes LIST        comma-separated: paper, demo, ct (default paper,demo,ct; ct: a generated\n"
    "                       head CT with thin shells, 0.9 mm voxels, ct-bone table)\n"
    "  --size WxH           image size (default 256x256)\n"
    "  --repeat N           renders per configuration, median reported (default 3)\n"
    "  --threads N          worker threads (default all cores)\n"
    "  --time wall|cpu      time basis: wall clock (default) or process CPU time (steadier on a\n"
    "                       shared machine; use with --threads 1)\n"
    "  --azimuth DEG, --elevation DEG   view (default 30, 15)\n"
    "  --zoom F             magnification (default 1: the scene fills the image)\n"
    "  --no-vtk             leave VTK's points out even when its peer is installed\n"
    "  --quick              20 configurations instead of 95 (steps 1, 1/2, 1/4: default, other phase,\n"
    "                       pre-integrated, adaptive; --refine 4 at 1 and 1/2), for iterating\n"
    "  --images DIR         also write, per scene, the reference and the images of the settings at\n"
    "                       1/2 voxel with ERT 0.99 (fixed phase, jitter, pre-integrated, both) as PNG\n"
    "  --brain PATH, --head PATH        paper scene files (default Colin27 from mricron-data)\n";

}  // namespace

int chart(const Args& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] != "speed-accuracy") return fail("chart: unknown chart '" + args[0] + "' (expected speed-accuracy)");
  std::string out_svg, scenes = "paper,demo,ct", brain = kColinBrain, head = kColinHead;
  SpeedAccuracyOptions opt;
  opt.camera.width = opt.camera.height = 256;
  opt.camera.azimuth_deg = 30.0;
  opt.camera.elevation_deg = 15.0;
  bool with_vtk = true;
  std::string images_dir;
  RenderJob view;  // the view options, parsed by the render option table
  view.camera = opt.camera;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--no-vtk") {
      with_vtk = false;
      continue;
    }
    if (a == "--quick") {
      opt.configs = speed_accuracy_quick_configs();
      continue;
    }
    if (i + 1 >= args.size()) return fail(a + ": missing value (see rvx chart --help)");
    const std::string& v = args[++i];
    if (a == "-o") out_svg = v;
    else if (a == "--scenes") scenes = v;
    else if (a == "--brain") brain = v;
    else if (a == "--images") images_dir = v;
    else if (a == "--head") head = v;
    else if (a == "--time") {
      if (v != "wall" && v != "cpu") return fail("--time: expected wall or cpu, got '" + v + "'");
      opt.cpu_time = v == "cpu";
    }
    else if (a == "--size" || a == "--threads" || a == "--azimuth" || a == "--elevation" || a == "--zoom") {
      // As `rvx render` takes them: the same limits and messages.
      if (auto why = find_option(a)->apply(view, v); !why.empty()) return fail(a + ": " + why);
    } else if (a == "--repeat") {
      const auto n = parse_int(v);
      if (!n || *n <= 0 || *n > 1000) return fail(a + ": expected a positive count, got '" + v + "'");
      opt.repeats = *n;
    } else {
      return fail(a + ": unknown option (see rvx chart --help)");
    }
  }
  opt.camera = view.camera;
  opt.threads = view.settings.threads;
  if (out_svg.empty()) return fail("-o: an output file is required");
  if (auto why = check_output_path(out_svg, "svg"); !why.empty()) return fail("-o: " + why);
  namespace fs = std::filesystem;
  const std::string out_csv = out_svg.substr(0, out_svg.size() - 3) + "csv";

  std::vector<std::pair<std::string, Scene>> todo;
  std::stringstream list(scenes);
  for (std::string name; std::getline(list, name, ',');) {
    if (name == "paper") {
      auto s = load_paper_scene(brain, head);
      if (!s) return fail(s.error());
      todo.emplace_back("paper (Colin27 + head mesh)", std::move(s.value()));
    } else if (name == "demo") {
      todo.emplace_back("demo (CT phantom + instrument)", make_demo_scene());
    } else if (name == "ct") {
      todo.emplace_back("head CT phantom (thin shells; ct-bone)", make_head_ct_phantom());
    } else {
      return fail("--scenes: unknown scene '" + name + "' (expected paper, demo, ct)");
    }
  }
  if (todo.empty()) return fail("--scenes: no scene given");
  opt.progress = [](const std::string& line) { std::cout << "  " << line << "\n" << std::flush; };
  if (!images_dir.empty()) {
    if (!fs::is_directory(images_dir)) return fail("--images: '" + images_dir + "' is not a folder");
    // Scene names to file stems: the first word ("paper", "demo", "head"); labels to words.
    opt.image = [images_dir](const std::string& scene, const std::string& label, const Image& img) {
      const std::string stem = scene.substr(0, scene.find(' '));
      std::string what;
      if (label == "reference") what = "reference";
      else if (label == "1/2v oc ess .99") what = "fixed";
      else if (label == "1/2v oc ess .99 jit") what = "jitter";
      else if (label == "1/2v oc ess .99 pre") what = "pre";
      else if (label == "1/2v oc ess .99 pre jit") what = "pre_jitter";
      else if (label == "1/2v oc ess .99 adapt jit") what = "adaptive";
      else if (label == "VTK 1/2v") what = "vtk";
      else return;
      const std::string path = (fs::path(images_dir) / (stem + "_" + what + ".png")).string();
      if (auto st = write_png(path, Rgb8Image{img.width, img.height, img.to_rgb8()}); !st)
        std::cerr << "rvx chart: " << st.error() << "\n";
    };
  }
  std::string vtk_note;
  std::optional<VtkPeer> vtk;
  const bool volume_only = std::any_of(todo.begin(), todo.end(), [](const auto& t) { return t.second.meshes.empty(); });
  if (with_vtk && !volume_only) {
    vtk_note = "VTK not run: every scene here has meshes (the VTK peer renders volumes only).";
  } else if (with_vtk) {
    auto peer = VtkPeer::start();
    if (peer) {
      vtk.emplace(std::move(*peer));
      opt.vtk = &*vtk;
      vtk_note = "VTK " + vtk->version() + " vtkFixedPointVolumeRayCastMapper (crosses): same volume, table, view, "
                 "threads and reference, on scenes without meshes (the peer renders volumes only); time = its "
                 "mapper's own median.";
    } else {
      vtk_note = "VTK peer absent (" + peer.error() + "): packaging/install-bench-peers.sh installs it.";
    }
  } else {
    vtk_note = "VTK left out (--no-vtk).";
  }
  std::cout << vtk_note << "\n";

  std::vector<SpeedAccuracyRow> rows;
  for (const auto& [name, scene] : todo) {
    std::cout << "measuring " << name << "\n";
    auto r = measure_speed_accuracy(name, scene, opt);
    if (!r) return fail(r.error());
    rows.insert(rows.end(), r->begin(), r->end());
  }
  std::ostringstream machine;
  const unsigned threads = opt.threads > 0 ? unsigned(opt.threads) : std::thread::hardware_concurrency();
  machine << "One run, one machine: " << threads << " threads, " << opt.camera.width << "x" << opt.camera.height
          << " pixels, azimuth " << opt.camera.azimuth_deg << ", elevation " << opt.camera.elevation_deg << ", zoom " << opt.camera.zoom
          << "; time = median " << (opt.cpu_time ? "CPU" : "wall") << " time of " << opt.repeats << " frames (empty-space bricks built once per volume, kept between frames).";
  std::vector<std::string> notes = {machine.str(),
                                    "Error over pixels covered by the reference or the image, RGB in 0..1. "
                                    "Paper-scene head surface: extracted from ch2.nii.gz, decimated to 9,184 faces.",
                                    vtk_note};
  for (const auto& line : speed_accuracy_summary(rows)) notes.push_back(line);
  const std::string svg = chart_to_svg(speed_accuracy_chart(rows, notes, opt.cpu_time));
  if (auto st = write_text_atomically(out_csv, speed_accuracy_csv(rows)); !st) return fail(st.error());
  if (auto st = write_text_atomically(out_svg, svg); !st) return fail(st.error());
  for (const auto& line : speed_accuracy_summary(rows)) std::cout << line << "\n";
  std::cout << "wrote " << fs::absolute(out_svg).string() << " and " << fs::absolute(out_csv).string() << "\n";
  return 0;
}

}  // namespace rvx::cmd
