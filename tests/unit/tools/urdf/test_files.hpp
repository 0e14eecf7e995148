// Where the URDF tests find their files: the test URDFs beside them and the shipped cells.
#pragma once

#include <string>

namespace arcsym::test {

inline std::string urdf_data(const std::string& name) {
  return std::string(ARCSYM_URDF_TEST_DATA) + "/" + name;
}

inline std::string cell_file(const std::string& name) {
  return std::string(ARCSYM_CELLS_DIR) + "/" + name;
}

}  // namespace arcsym::test
