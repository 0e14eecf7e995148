#include "controller_cell.hpp"

#include <stdexcept>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/firmware/protocol_cell.hpp"
#include "cell_option.hpp"

namespace weldpath {

namespace proto = arcsym::firmware::protocol;

std::string cell_label(const std::string& name, const proto::Digest& d) {
  char hex[65];
  proto::digest_hex(d, hex, sizeof hex);
  return name + " (sha256 " + std::string(hex, 12) + ")";
}

std::string fetch_cell_text(IntakeClient& c) {
  std::string text;
  // A text of total bytes needs total / kMaxCellChunk + 1 parts; the first part says total.
  std::size_t parts_left = 1;
  std::uint32_t total = 0;
  do {
    c.send_u32(proto::MsgType::cell_req, static_cast<std::uint32_t>(text.size()));
    const Frame f = c.reply(5000);
    if (f.type == proto::MsgType::error) throw std::runtime_error(describe(f.as<proto::Error>()));
    if (f.type != proto::MsgType::cell_text)
      throw std::runtime_error(std::string("expected CELL_TEXT, got ") + proto::to_string(f.type));
    const auto m = f.as<proto::CellText>();
    if (text.empty()) {
      total = m.total;
      parts_left = total / proto::kMaxCellChunk + 1;
    }
    if (m.total != total || m.offset != text.size() || (m.count == 0 && text.size() < total))
      throw std::runtime_error("weldctl's cell text arrived out of order");
    text.append(m.bytes.data(), m.count);
  } while (text.size() < total && --parts_left > 0);
  if (text.size() != total) throw std::runtime_error("weldctl's cell text is incomplete");
  return text;
}

arcsym::cell::Cell controller_cell(IntakeClient& c, const proto::HelloAck& hello,
                                   const std::string& cell_file) {
  const std::string theirs = cell_label(hello.cell_name.data(), hello.cell_digest);
  if (!cell_file.empty()) {
    arcsym::cell::Cell mine = load_cell(cell_file);
    const proto::CellIdentity id = proto::cell_identity(mine);
    if (id.digest != hello.cell_digest)
      throw std::runtime_error("--cell " + cell_file + " is cell " +
                               cell_label(mine.name, id.digest) + ", but weldctl runs cell " +
                               theirs +
                               ": a plan for another robot is refused (leave out --cell to plan "
                               "with weldctl's cell, or start weldctl with this one)");
    return mine;
  }
  // The built-in Puma is a DH chain; its resolved text is the same robot as a joint list, whose
  // products round differently in the last bit. weldctl runs the built-in cell unless told
  // otherwise, so that cell, matched by its digest, is planned with in its own form.
  const arcsym::cell::Cell built_in = arcsym::cell::puma560_cell();
  if (proto::cell_identity(built_in).digest == hello.cell_digest) return built_in;
  const std::string text = fetch_cell_text(c);
  arcsym::cell::CellResult r = arcsym::cell::parse_cell(text, "weldctl's cell", ".");
  if (!r.ok) throw std::runtime_error("weldctl's cell " + theirs + " cannot be read: " + r.error);
  if (proto::cell_identity(r.cell).digest != hello.cell_digest)
    throw std::runtime_error("weldctl's cell text is not the cell " + theirs + " it names");
  return std::move(r.cell);
}

}  // namespace weldpath
