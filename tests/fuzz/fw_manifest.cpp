// Fuzz harness: the bundle manifest (tools/fwupdate/src/manifest.cpp). A manifest that parses
// must format back to text that parses to the same fields (it is what gets signed), and its
// version must order equal to itself.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "arcsym/fwupdate/manifest.hpp"

using namespace arcsym::fwupdate;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string why;
  const auto m = parse_manifest(text, &why);
  if (!m) {
    if (why.empty()) std::abort();
    return 0;
  }
  const auto again = parse_manifest(format_manifest(*m));
  if (!again || again->version != m->version || again->parts.size() != m->parts.size() ||
      again->compatible != m->compatible || again->created != m->created)
    std::abort();
  if (compare_versions(m->version, m->version) != 0) std::abort();
  return 0;
}
