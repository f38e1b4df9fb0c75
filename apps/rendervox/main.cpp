// rendervox: the Qt application (a window over the shared scene and caster).
#include "gui/main_window.h"

int main(int argc, char** argv) { return rvx::gui::run_application(argc, argv); }
