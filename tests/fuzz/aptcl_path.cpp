// Fuzz harness: an APT-CL cutter-location file (tools/weldpath/src/aptcl_path.cpp, timed by
// path_files.cpp's sample_polyline) and the validator behind it. See path_files_common.hpp.
#include "path_files_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  arcsym::fuzz::load_and_validate("path.apt", data, size);
  return 0;
}
