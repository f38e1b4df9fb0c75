#pragma once
// Siemens' private CSA header (DICOM tag (0029,xx10) "CSA Image Header Info", creator "SIEMENS
// CSA HEADER"), as far as mosaics need it: NumberOfImagesInMosaic and SliceNormalVector. Only
// the "SV10" (CSA2) layout that scanners have written since about 2004 is read.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scene/result.h"

namespace rvx {

// Element name -> its values (strings, trailing NULs and spaces removed). Every length is
// checked against the bytes that are there.
Result<std::map<std::string, std::vector<std::string>>> parse_siemens_csa(std::string_view bytes);

}  // namespace rvx
