#pragma once
// rendervox [PATH] [--scene FILE] [the rvx render options] [--screenshot OUT.png]
//           [--window-shot OUT.png] [--save-scene FILE]
// PATH (as a file manager passes it) is a volume, a DICOM folder, a scene file or a mesh. The
// options are the command line's own table (libs/cli), so they mean what they mean to rvx render.
namespace rvx::gui {

int run_application(int argc, char** argv);

}  // namespace rvx::gui
