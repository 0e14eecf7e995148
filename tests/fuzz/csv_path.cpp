// Fuzz harness: a CSV weld path file (tools/weldpath/src/csv_path.cpp, resampled by
// path_files.cpp) and the validator behind it. See path_files_common.hpp.
#include "path_files_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  arcsym::fuzz::load_and_validate("path.csv", data, size);
  return 0;
}
