#pragma once
// Writers go through a temporary file renamed into place, so a failed write never leaves a
// partial output file behind.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "scene/result.h"

namespace rvx {

// Calls write(temp_path); on success renames temp_path to `path`, otherwise removes it.
Status write_atomically(const std::string& path,
                        const std::function<Status(const std::string& temp_path)>& write);

// Writes `text` to `path` through write_atomically.
Status write_text_atomically(const std::string& path, const std::string& text);

// One output of a command that writes several: its path and how to write it to a temporary.
struct PendingOutput {
  std::string path;
  std::function<Status(const std::string& temp_path)> write;
};

// Writes every output to its temporary file, and renames them into place only when all of them
// succeeded: a failing second output (a stats file) leaves no first one (the PNG) either.
Status write_together(const std::vector<PendingOutput>& outputs);

// Writes `text` to `file` as it is (for use inside write_atomically / write_together).
Status write_text_file(const std::string& file, const std::string& text, const std::string& name);

// The one check of an output path, made before any work so that a bad path fails fast and
// nothing is written: empty, or what is wrong, worded to follow the flag or the word "output"
// ("must end in .png, not 'x.jpg'", "folder 'y' does not exist").
std::string check_output_path(const std::string& path, const char* extension);
// The same for a file that may end in any of `extensions` ("nii", "nii.gz", ...).
std::string check_output_path(const std::string& path, std::span<const char* const> extensions);

}  // namespace rvx
