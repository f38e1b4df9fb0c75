// rvx: the RenderVox command line. Argument dispatch only; the work is in libs/ and io/.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "cli/options.h"
#include "commands.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const rvx::cmd::Args&);
};

const Command kCommands[] = {
    {"render", "render a volume and meshes (or the embedded demo) to a PNG", rvx::cmd::render},
    {"series", "list the DICOM series in a folder and their problems", rvx::cmd::series},
    {"info", "geometry and value range of a volume (DICOM, NIfTI, MetaImage)", rvx::cmd::info},
    {"convert", "write a volume (e.g. a DICOM series) as NIfTI", rvx::cmd::convert},
    {"plan", "list the beams of an RT Plan (IEC 61217 angles, jaws, MLC, control points)", rvx::cmd::plan},
    {"chart", "speed-accuracy chart (SVG + CSV) of the sampling settings", rvx::cmd::chart},
    {"bench", "benchmarks: 'rvx bench paper' reproduces the seed paper's tables", rvx::cmd::bench},
};

void usage() {
  std::cout << "usage: rvx <command> [options]\n\ncommands:\n";
  for (const auto& c : kCommands) std::cout << "  " << c.name << "\t" << c.summary << "\n";
  std::cout << "\n'rvx <command> --help' shows a command's options.\n";
}

}  // namespace

namespace rvx::cmd {
int fail(const std::string& message) {
  std::cerr << "rvx: " << message << "\n";
  return 1;
}
int fail(const Error& error) { return fail(flag_message(error)); }
}  // namespace rvx::cmd

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  rvx::cmd::Args args(argv + 2, argv + argc);
  for (const auto& c : kCommands)
    if (!std::strcmp(argv[1], c.name)) {
      try {
        return c.run(args);
      } catch (const std::exception& e) {
        return rvx::cmd::fail(std::string("internal error: ") + e.what());
      }
    }
  return rvx::cmd::fail(std::string("unknown command '") + argv[1] + "' (see rvx --help)");
}
