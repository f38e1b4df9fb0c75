#pragma once
// Shared by the tests: golden-image comparison with a tolerance.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "render/image.h"

namespace rvx {

// Compares with testdata/golden/NAME: at most 0.1% of pixels may differ by more than 2 of 255
// in some channel, and none by more than 24 (compilers may round a few samples differently).
// With RVX_UPDATE_GOLDEN=1 in the environment it writes the baseline instead.
void expect_matches_golden(const Image& image, const std::string& name);

}  // namespace rvx
