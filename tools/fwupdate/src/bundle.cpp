#include "arcsym/fwupdate/bundle.hpp"

#include <archive.h>
#include <archive_entry.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "arcsym/fwupdate/crypto.hpp"

namespace arcsym::fwupdate {

namespace {

constexpr std::size_t kMaxManifestBytes = 64 * 1024;
constexpr std::size_t kChunk = 1 << 16;

bool fail(std::string* why, std::string text) {
  if (why) *why = std::move(text);
  return false;
}

struct ArchiveWriteFree {
  void operator()(archive* a) const { archive_write_free(a); }
};
struct ArchiveReadFree {
  void operator()(archive* a) const { archive_read_free(a); }
};
struct EntryFree {
  void operator()(archive_entry* e) const { archive_entry_free(e); }
};

bool write_member(archive* a, const std::string& name, std::uint64_t size, std::uint64_t mtime,
                  FILE* from, const std::string& inline_data, std::string* why) {
  std::unique_ptr<archive_entry, EntryFree> e(archive_entry_new());
  archive_entry_set_pathname(e.get(), name.c_str());
  archive_entry_set_size(e.get(), static_cast<la_int64_t>(size));
  archive_entry_set_filetype(e.get(), AE_IFREG);
  archive_entry_set_perm(e.get(), 0644);
  archive_entry_set_mtime(e.get(), static_cast<time_t>(mtime), 0);
  archive_entry_set_uid(e.get(), 0);
  archive_entry_set_gid(e.get(), 0);
  archive_entry_set_uname(e.get(), "root");
  archive_entry_set_gname(e.get(), "root");
  if (archive_write_header(a, e.get()) != ARCHIVE_OK)
    return fail(why, name + ": " + archive_error_string(a));
  if (!from) {
    if (archive_write_data(a, inline_data.data(), inline_data.size()) !=
        static_cast<la_ssize_t>(inline_data.size()))
      return fail(why, name + ": " + archive_error_string(a));
    return true;
  }
  std::vector<char> buf(kChunk);
  std::uint64_t done = 0;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), from)) > 0) {
    if (archive_write_data(a, buf.data(), n) != static_cast<la_ssize_t>(n))
      return fail(why, name + ": " + archive_error_string(a));
    done += n;
  }
  if (done != size) return fail(why, name + ": changed size while being bundled");
  return true;
}

/// libarchive's reader over a byte range of a file descriptor (a bundle file, or a disk slot).
struct RangeReader {
  BundleSource src;
  std::uint64_t pos = 0;
  std::vector<char> buf = std::vector<char>(kChunk);

  static la_ssize_t read(archive* a, void* self, const void** out) {
    auto* r = static_cast<RangeReader*>(self);
    const std::uint64_t left = r->src.size - r->pos;
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(left, kChunk));
    if (want == 0) return 0;
    ssize_t n;
    do {
      n = ::pread(r->src.fd, r->buf.data(), want, static_cast<off_t>(r->src.offset + r->pos));
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
      archive_set_error(a, errno, "read: %s", std::strerror(errno));
      return -1;
    }
    r->pos += static_cast<std::uint64_t>(n);
    *out = r->buf.data();
    return n;
  }
};

/// Reads the current member whole into `out` (small members only).
bool read_small_member(archive* a, archive_entry* e, std::string& out, std::string* why) {
  const la_int64_t size = archive_entry_size(e);
  if (size < 0 || static_cast<std::uint64_t>(size) > kMaxManifestBytes)
    return fail(why, std::string(archive_entry_pathname(e)) + ": implausible size");
  out.resize(static_cast<std::size_t>(size));
  if (archive_read_data(a, out.data(), out.size()) != size)
    return fail(why, std::string(archive_entry_pathname(e)) + ": truncated");
  return true;
}

bool next_member(archive* a, archive_entry** e, const char* expected, std::string* why) {
  const int rc = archive_read_next_header(a, e);
  if (rc == ARCHIVE_EOF) return fail(why, std::string("bundle ends before '") + expected + "'");
  if (rc != ARCHIVE_OK)
    return fail(why, std::string("not a readable bundle (") + archive_error_string(a) + ")");
  if (archive_entry_filetype(*e) != AE_IFREG || std::strcmp(archive_entry_pathname(*e), expected))
    return fail(why, std::string("bundle member '") + archive_entry_pathname(*e) + "' where '" +
                         expected + "' belongs");
  return true;
}

}  // namespace

bool write_bundle(const std::string& out_path, const std::string& manifest_text,
                  const std::string& signature, const std::vector<PartFile>& parts,
                  std::uint64_t mtime, std::string* why) {
  const std::string tmp = out_path + ".tmp";
  std::unique_ptr<archive, ArchiveWriteFree> a(archive_write_new());
  archive_write_set_format_ustar(a.get());
  archive_write_add_filter_none(a.get());
  if (archive_write_open_filename(a.get(), tmp.c_str()) != ARCHIVE_OK)
    return fail(why, tmp + ": " + archive_error_string(a.get()));
  bool ok =
      write_member(a.get(), "manifest", manifest_text.size(), mtime, nullptr, manifest_text, why) &&
      write_member(a.get(), "manifest.sig", signature.size(), mtime, nullptr, signature, why);
  for (const PartFile& p : parts) {
    if (!ok) break;
    FILE* f = std::fopen(p.path.c_str(), "rb");
    if (!f) {
      ok = fail(why, p.path + ": " + std::strerror(errno));
      break;
    }
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    std::fseek(f, 0, SEEK_SET);
    ok = write_member(a.get(), p.name, static_cast<std::uint64_t>(size), mtime, f, {}, why);
    std::fclose(f);
  }
  if (archive_write_close(a.get()) != ARCHIVE_OK && ok)
    ok = fail(why, tmp + ": " + archive_error_string(a.get()));
  if (ok && std::rename(tmp.c_str(), out_path.c_str()) != 0)
    ok = fail(why, out_path + ": " + std::strerror(errno));
  if (!ok) std::remove(tmp.c_str());
  return ok;
}

std::optional<BundleContents> read_bundle(const BundleSource& src, std::string_view pub_pem,
                                          const std::string& extract_dir, std::string* why) {
  RangeReader reader{src};
  std::unique_ptr<archive, ArchiveReadFree> a(archive_read_new());
  archive_read_support_format_tar(a.get());
  if (archive_read_open(a.get(), &reader, nullptr, &RangeReader::read, nullptr) != ARCHIVE_OK) {
    fail(why, std::string("not a readable bundle (") + archive_error_string(a.get()) + ")");
    return std::nullopt;
  }
  BundleContents out;
  archive_entry* e = nullptr;
  std::string sig;
  if (!next_member(a.get(), &e, "manifest", why) ||
      !read_small_member(a.get(), e, out.manifest_text, why) ||
      !next_member(a.get(), &e, "manifest.sig", why) || !read_small_member(a.get(), e, sig, why))
    return std::nullopt;
  // Nothing the manifest says is believed before its signature checks out.
  if (!pub_pem.empty()) {
    std::string vwhy;
    if (!verify(pub_pem, out.manifest_text, sig, &vwhy)) {
      fail(why, "signature check failed: " + vwhy);
      return std::nullopt;
    }
    out.signature_checked = true;
  }
  std::string mwhy;
  auto m = parse_manifest(out.manifest_text, &mwhy);
  if (!m) {
    fail(why, "manifest refused: " + mwhy);
    return std::nullopt;
  }
  out.manifest = *m;

  std::vector<char> buf(kChunk);
  for (const ManifestPart& p : out.manifest.parts) {
    if (!next_member(a.get(), &e, p.name.c_str(), why)) return std::nullopt;
    if (archive_entry_size(e) != static_cast<la_int64_t>(p.size)) {
      fail(why, "part '" + p.name + "' is " + std::to_string(archive_entry_size(e)) +
                    " bytes; the manifest says " + std::to_string(p.size));
      return std::nullopt;
    }
    FILE* sink = nullptr;
    const std::string dest = extract_dir.empty() ? "" : extract_dir + "/" + p.name;
    if (!dest.empty() && !(sink = std::fopen((dest + ".tmp").c_str(), "wb"))) {
      fail(why, dest + ".tmp: " + std::strerror(errno));
      return std::nullopt;
    }
    Sha256 h;
    std::uint64_t got = 0;
    la_ssize_t n;
    bool io_ok = true;
    while ((n = archive_read_data(a.get(), buf.data(), buf.size())) > 0) {
      h.update(buf.data(), static_cast<std::size_t>(n));
      if (sink)
        io_ok = io_ok && std::fwrite(buf.data(), 1, static_cast<std::size_t>(n), sink) ==
                             static_cast<std::size_t>(n);
      got += static_cast<std::uint64_t>(n);
    }
    if (sink) io_ok = std::fclose(sink) == 0 && io_ok;
    const std::string digest = h.hex();
    std::string problem;
    if (n < 0)
      problem = "part '" + p.name + "' unreadable (" + archive_error_string(a.get()) + ")";
    else if (got != p.size)
      problem = "part '" + p.name + "' truncated";
    else if (digest != p.sha256)
      problem = "part '" + p.name + "' does not match its SHA-256 in the manifest";
    else if (!io_ok)
      problem = dest + ": write error";
    if (!problem.empty()) {
      if (!dest.empty()) std::remove((dest + ".tmp").c_str());
      fail(why, problem);
      return std::nullopt;
    }
    if (!dest.empty() && std::rename((dest + ".tmp").c_str(), dest.c_str()) != 0) {
      fail(why, dest + ": " + std::strerror(errno));
      return std::nullopt;
    }
  }
  const int rc = archive_read_next_header(a.get(), &e);
  if (rc != ARCHIVE_EOF) {
    fail(why, rc == ARCHIVE_OK
                  ? std::string("unexpected extra member '") + archive_entry_pathname(e) +
                        "' after the parts"
                  : std::string("damaged after the parts (") + archive_error_string(a.get()) + ")");
    return std::nullopt;
  }
  return out;
}

}  // namespace arcsym::fwupdate
