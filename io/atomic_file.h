#pragma once
// Writers go through a temporary file renamed into place, so a failed write never leaves a
// partial output file behind.
#include <functional>
#include <string>

#include "scene/result.h"

namespace rvx {

// Calls write(temp_path); on success renames temp_path to `path`, otherwise removes it.
Status write_atomically(const std::string& path,
                        const std::function<Status(const std::string& temp_path)>& write);

// Writes `text` to `path` through write_atomically.
Status write_text_atomically(const std::string& path, const std::string& text);

// Checked before any work, so that a bad output path fails fast and nothing is written: empty,
// or what is wrong ("'x.jpg' must end in .png", "folder 'y' does not exist").
std::string check_output_path(const std::string& path, const char* extension);

}  // namespace rvx
