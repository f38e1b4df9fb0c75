// rendervox: the Qt application (gui/application.h).
#include "gui/application.h"

int main(int argc, char** argv) { return rvx::gui::run_application(argc, argv); }
