// Fuzz harness: the URDF loader (tools/urdf: urdfdom's parser, then the chain walk of
// urdf_chain.cpp) on arbitrary XML, between the link names the shipped cells use. A refused
// file must say why; an accepted chain ends in a finite flange.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "arcsym/urdf/urdf_chain.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = arcsym::fuzz::write_input("robot.urdf", data, size);
  static const char* const kEnds[][2] = {{"base_link", "tool0"}, {"base_link", "flange"}};
  for (const auto& e : kEnds) {
    arcsym::cell::UrdfChain chain;
    std::string why;
    if (!arcsym::urdf::read_urdf_chain(path, e[0], e[1], chain, why)) {
      if (why.empty()) std::abort();
      continue;
    }
    if (!chain.flange.p.allFinite() || !chain.flange.R.allFinite()) std::abort();
  }
  return 0;
}
