// rvx chart speed-accuracy: the speed-accuracy study (bench/speed_accuracy) on the paper scene,
// the CT-like demo and the generated head CT, written as SVG and CSV. Argument handling and file
// writing only.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "commands.h"
#include "io/atomic_file.h"
#include "bench/ct_phantom.h"
#include "bench/paper_scene.h"
#include "cli/options.h"
#include "cli/parse.h"
#include "bench/speed_accuracy.h"
#include "scene/demo_scene.h"

namespace rvx::cmd {
namespace {

const char* kUsage =
    "usage: rvx chart speed-accuracy -o FILE.svg [options]\n"
    "Renders each scene with steps 4, 2, 1, 1/2, 1/4 voxel, opacity correction on/off, empty-space\n"
    "skipping on/off and ERT 1.0/0.99/0.9, times each (median of --repeat), compares it with a\n"
    "reference at 1/16 voxel and writes the chart (FILE.svg) and the table (FILE.csv beside it).\n\n"
    "  -o FILE.svg          output chart; FILE.csv is written next to it\n"
    "  --scenes LIST        comma-separated: paper, demo, ct (default paper,demo,ct; ct: a generated\n"
    "                       head CT with thin shells, 0.9 mm voxels, ct-bone table)\n"
    "  --size WxH           image size (default 256x256)\n"
    "  --repeat N           renders per configuration, median reported (default 3)\n"
    "  --threads N          worker threads (default all cores)\n"
    "  --time wall|cpu      time basis: wall clock (default) or process CPU time (steadier on a\n"
    "                       shared machine; use with --threads 1)\n"
    "  --azimuth DEG, --elevation DEG   view (default 30, 15)\n"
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
  RenderJob view;  // the view options, parsed by the render option table
  view.camera = opt.camera;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= args.size()) return fail(a + ": missing value (see rvx chart --help)");
    const std::string& v = args[++i];
    if (a == "-o") out_svg = v;
    else if (a == "--scenes") scenes = v;
    else if (a == "--brain") brain = v;
    else if (a == "--head") head = v;
    else if (a == "--time") {
      if (v != "wall" && v != "cpu") return fail("--time: expected wall or cpu, got '" + v + "'");
      opt.cpu_time = v == "cpu";
    }
    else if (a == "--size" || a == "--threads" || a == "--azimuth" || a == "--elevation") {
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
      todo.emplace_back("head CT phantom (thin shells, ct-bone)", make_head_ct_phantom());
    } else {
      return fail("--scenes: unknown scene '" + name + "' (expected paper, demo, ct)");
    }
  }
  if (todo.empty()) return fail("--scenes: no scene given");
  opt.progress = [](const std::string& line) { std::cout << "  " << line << "\n" << std::flush; };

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
          << " pixels, azimuth " << opt.camera.azimuth_deg << ", elevation " << opt.camera.elevation_deg
          << "; time = median " << (opt.cpu_time ? "CPU" : "wall") << " time of " << opt.repeats << " frames (empty-space bricks built once per volume, kept between frames).";
  std::vector<std::string> notes = {machine.str(),
                                    "Error over pixels covered by the reference or the image, RGB in 0..1. "
                                    "Paper-scene head surface: extracted from ch2.nii.gz, decimated to 9,184 faces."};
  for (const auto& line : speed_accuracy_summary(rows)) notes.push_back(line);
  const std::string svg = chart_to_svg(speed_accuracy_chart(rows, notes, opt.cpu_time));
  if (auto st = write_text_atomically(out_csv, speed_accuracy_csv(rows)); !st) return fail(st.error());
  if (auto st = write_text_atomically(out_svg, svg); !st) return fail(st.error());
  for (const auto& line : speed_accuracy_summary(rows)) std::cout << line << "\n";
  std::cout << "wrote " << fs::absolute(out_svg).string() << " and " << fs::absolute(out_csv).string() << "\n";
  return 0;
}

}  // namespace rvx::cmd
