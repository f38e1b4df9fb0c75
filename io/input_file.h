#pragma once
// Opening a file given on the command line, checked first: a FIFO or device would block or never
// end, a folder or an empty file is a mistake, and a file larger than the memory left cannot be
// read whole. Messages name the file and the problem.
#include <cstdint>
#include <string>

#include "scene/result.h"

namespace rvx {

// Empty if `path` names a non-empty regular file; otherwise "<path>: <problem>". `what` names
// the expected content in the message ("mesh", "volume").
std::string check_input_file(const std::string& path, const char* what);

// The whole file, after check_input_file and a check that it fits in the memory available.
Result<std::string> read_input_file(const std::string& path, const char* what);

// Memory the system can still give this process (MemAvailable), in bytes; 0 if unknown.
std::uint64_t available_memory_bytes();

// Empty if `peak_bytes` fit in the memory available; otherwise the problem, e.g. "needs 6.0 GiB
// of memory for the voxels (4.2 GiB available)".
std::string check_memory(std::uint64_t peak_bytes, const char* what);

}  // namespace rvx
