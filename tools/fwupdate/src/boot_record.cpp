#include "arcsym/fwupdate/boot_record.hpp"

#include <zlib.h>

#include <charconv>
#include <cstdio>
#include <cstring>
#include <vector>

namespace arcsym::fwupdate {

namespace {

constexpr std::string_view kMagic = "arcsym-boot-record 1";

std::uint32_t crc32_of(std::string_view text) {
  return static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
}

template <typename T>
bool parse_number(std::string_view s, T& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_slot_ref(std::string_view s, int& out) {
  if (s == "none") {
    out = -1;
    return true;
  }
  if (s == "A" || s == "B") {
    out = s == "A" ? 0 : 1;
    return true;
  }
  return false;
}

void set_why(std::string* why, std::string text) {
  if (why) *why = std::move(text);
}

/// Splits "key rest of line" at the first space.
void split_first(std::string_view line, std::string_view& key, std::string_view& rest) {
  const auto sp = line.find(' ');
  key = line.substr(0, sp);
  rest = sp == std::string_view::npos ? std::string_view{} : line.substr(sp + 1);
}

bool apply_slot_field(SlotInfo& s, std::string_view field, std::string_view value) {
  if (field == "state") {
    const auto st = slot_state_from(value);
    if (!st) return false;
    s.state = *st;
    return true;
  }
  if (field == "offset") return parse_number(value, s.offset);
  if (field == "version") {
    s.version = value == "-" ? "" : std::string(value);
    return true;
  }
  if (field == "bundle-size") return parse_number(value, s.bundle_size);
  if (field == "bundle-sha256") {
    s.bundle_sha256 = value == "-" ? "" : std::string(value);
    return true;
  }
  if (field == "tries") return parse_number(value, s.tries_left) && s.tries_left >= 0;
  if (field == "reason") {
    s.reason = value == "-" ? "" : std::string(value);
    return true;
  }
  return false;
}

}  // namespace

const char* to_string(SlotState s) {
  switch (s) {
    case SlotState::empty:
      return "empty";
    case SlotState::writing:
      return "writing";
    case SlotState::installed:
      return "installed";
    case SlotState::good:
      return "good";
    case SlotState::bad:
      return "bad";
  }
  return "?";
}

std::optional<SlotState> slot_state_from(std::string_view s) {
  for (SlotState v : {SlotState::empty, SlotState::writing, SlotState::installed, SlotState::good,
                      SlotState::bad})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

std::string clean_reason(std::string_view reason) {
  std::string out;
  for (char c : reason) {
    if (out.size() >= 300) break;
    out += (c >= 0x20 && c < 0x7f) ? c : ' ';
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

bool encode_record(const BootRecord& r, RecordBlock& out, std::string* why) {
  std::string text(kMagic);
  auto line = [&text](const char* key, const std::string& value) {
    text += '\n';
    text += key;
    text += ' ';
    text += value.empty() ? "-" : value;
  };
  line("sequence", std::to_string(r.sequence));
  line("compatible", r.compatible);
  line("slot-size", std::to_string(r.slot_size));
  line("try", slot_name(r.try_slot));
  line("good", slot_name(r.good_slot));
  line("booted", slot_name(r.booted_slot));
  line("boot-count", std::to_string(r.boot_count));
  for (int i = 0; i < kSlots; ++i) {
    const SlotInfo& s = r.slot[static_cast<std::size_t>(i)];
    const std::string p = std::string("slot ") + slot_name(i) + " ";
    line((p + "state").c_str(), to_string(s.state));
    line((p + "offset").c_str(), std::to_string(s.offset));
    line((p + "version").c_str(), s.version);
    line((p + "bundle-size").c_str(), std::to_string(s.bundle_size));
    line((p + "bundle-sha256").c_str(), s.bundle_sha256);
    line((p + "tries").c_str(), std::to_string(s.tries_left));
    line((p + "reason").c_str(), clean_reason(s.reason));
  }
  text += '\n';
  char crc[32];
  std::snprintf(crc, sizeof crc, "crc32 %08x\n", crc32_of(text));
  text += crc;
  if (text.size() > out.size()) {
    set_why(why, "record text of " + std::to_string(text.size()) + " bytes exceeds the block");
    return false;
  }
  out.fill('\0');
  std::memcpy(out.data(), text.data(), text.size());
  return true;
}

std::optional<BootRecord> decode_record(std::span<const char> block, std::string* why) {
  const std::string_view all(block.data(), block.size());
  const std::string_view text = all.substr(0, all.find('\0'));
  if (text.empty()) {
    set_why(why, "blank");
    return std::nullopt;
  }
  if (text.substr(0, kMagic.size()) != kMagic || text.size() == kMagic.size() ||
      text[kMagic.size()] != '\n') {
    set_why(why, "not an arcsym boot record");
    return std::nullopt;
  }
  // The CRC line closes the text; everything before it is covered.
  const auto crc_at = text.rfind("crc32 ");
  if (crc_at == std::string_view::npos || crc_at == 0 || text[crc_at - 1] != '\n' ||
      text.back() != '\n') {
    set_why(why, "torn (no CRC line)");
    return std::nullopt;
  }
  std::uint32_t stored = 0;
  const std::string_view hex = text.substr(crc_at + 6, text.size() - crc_at - 7);
  const auto pr = std::from_chars(hex.data(), hex.data() + hex.size(), stored, 16);
  if (pr.ec != std::errc() || pr.ptr != hex.data() + hex.size() || hex.size() != 8) {
    set_why(why, "torn (unreadable CRC)");
    return std::nullopt;
  }
  if (crc32_of(text.substr(0, crc_at)) != stored) {
    set_why(why, "torn (CRC mismatch)");
    return std::nullopt;
  }

  BootRecord r;
  bool seen_sequence = false, seen_compatible = false;
  std::string_view body = text.substr(kMagic.size() + 1, crc_at - kMagic.size() - 1);
  while (!body.empty()) {
    const auto nl = body.find('\n');
    const std::string_view ln = body.substr(0, nl);
    body = nl == std::string_view::npos ? std::string_view{} : body.substr(nl + 1);
    std::string_view key, rest;
    split_first(ln, key, rest);
    bool ok = true;
    if (key == "sequence") {
      ok = parse_number(rest, r.sequence);
      seen_sequence = ok;
    } else if (key == "compatible") {
      r.compatible = std::string(rest);
      seen_compatible = !rest.empty() && rest != "-";
    } else if (key == "slot-size") {
      ok = parse_number(rest, r.slot_size);
    } else if (key == "try") {
      ok = parse_slot_ref(rest, r.try_slot);
    } else if (key == "good") {
      ok = parse_slot_ref(rest, r.good_slot);
    } else if (key == "booted") {
      ok = parse_slot_ref(rest, r.booted_slot);
    } else if (key == "boot-count") {
      ok = parse_number(rest, r.boot_count);
    } else if (key == "slot") {
      std::string_view name, field_value, field, value;
      split_first(rest, name, field_value);
      split_first(field_value, field, value);
      int idx = -1;
      ok = parse_slot_ref(name, idx) && idx >= 0 &&
           apply_slot_field(r.slot[static_cast<std::size_t>(idx)], field, value);
    }  // unknown keys are skipped: a newer tool may add fields
    if (!ok) {
      set_why(why, "bad line '" + std::string(ln) + "'");
      return std::nullopt;
    }
  }
  if (!seen_sequence || !seen_compatible) {
    set_why(why, "sequence or compatible missing");
    return std::nullopt;
  }
  return r;
}

std::optional<BootRecord> pick_record(std::span<const char> copy0, std::span<const char> copy1,
                                      int* winner, std::string* why) {
  std::string why0, why1;
  auto r0 = decode_record(copy0, &why0);
  auto r1 = decode_record(copy1, &why1);
  if (!r0 && !r1) {
    set_why(why, "no valid boot record (copy 0: " + why0 + "; copy 1: " + why1 + ")");
    return std::nullopt;
  }
  const bool take1 = r1 && (!r0 || r1->sequence > r0->sequence);
  if (winner) *winner = take1 ? 1 : 0;
  return take1 ? r1 : r0;
}

}  // namespace arcsym::fwupdate
