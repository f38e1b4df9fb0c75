#pragma once
// A look at a NIfTI-1 header before ITK reads the file: ITK's niftilib prints its own complaints
// to stderr and allocates whatever the header claims, so impossible headers are refused here
// with one clear message first.
#include <string>

namespace rvx {

// Empty string if the header is plausible (or not NIfTI-1: left to ITK); otherwise the problem.
std::string check_nifti_header(const std::string& path);

}  // namespace rvx
