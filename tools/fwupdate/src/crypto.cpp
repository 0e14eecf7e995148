#include "arcsym/fwupdate/crypto.hpp"

#include <fcntl.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace arcsym::fwupdate {

namespace {

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  if (e == 0) return "unknown OpenSSL error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  return buf;
}

bool fail(std::string* why, std::string text) {
  if (why) *why = std::move(text);
  return false;
}

struct PkeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct MdCtxFree {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};
struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
using Pkey = std::unique_ptr<EVP_PKEY, PkeyFree>;

std::string to_hex(const unsigned char* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (std::size_t i = 0; i < n; ++i) {
    s[2 * i] = digits[p[i] >> 4];
    s[2 * i + 1] = digits[p[i] & 15];
  }
  return s;
}

/// Opens `path` for writing with `mode`, refusing an existing file.
FILE* create_exclusive(const std::string& path, mode_t mode, std::string* why) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) {
    fail(why, path + ": " + std::strerror(errno) +
                  (errno == EEXIST ? " (refusing to overwrite a key)" : ""));
    return nullptr;
  }
  return ::fdopen(fd, "w");
}

Pkey public_key_from(std::string_view pem) {
  std::unique_ptr<BIO, BioFree> bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
  return Pkey(bio ? PEM_read_bio_PUBKEY(bio.get(), nullptr, nullptr, nullptr) : nullptr);
}

}  // namespace

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  EVP_DigestInit_ex(ctx_, EVP_sha256(), nullptr);
}
Sha256::~Sha256() {
  EVP_MD_CTX_free(ctx_);
}
void Sha256::update(const void* data, std::size_t n) {
  EVP_DigestUpdate(ctx_, data, n);
}
std::string Sha256::hex() {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx_, md, &n);
  return to_hex(md, n);
}

std::optional<std::string> sha256_file(const std::string& path, std::string* why) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    fail(why, path + ": " + std::strerror(errno));
    return std::nullopt;
  }
  Sha256 h;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) h.update(buf, n);
  const bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) {
    fail(why, path + ": read error");
    return std::nullopt;
  }
  return h.hex();
}

bool generate_keypair(const std::string& key_path, const std::string& pub_path, std::string* why) {
  if (::access(pub_path.c_str(), F_OK) == 0)
    return fail(why, pub_path + ": exists (refusing to overwrite a key)");
  Pkey key(EVP_PKEY_Q_keygen(nullptr, nullptr, "ED25519"));
  if (!key) return fail(why, "Ed25519 key generation failed: " + openssl_error());
  FILE* f = create_exclusive(key_path, 0600, why);
  if (!f) return false;
  const bool ok_key = PEM_write_PrivateKey(f, key.get(), nullptr, nullptr, 0, nullptr, nullptr);
  if (std::fclose(f) != 0 || !ok_key) return fail(why, key_path + ": cannot write the key");
  FILE* p = create_exclusive(pub_path, 0644, why);
  if (!p) return false;
  const bool ok_pub = PEM_write_PUBKEY(p, key.get());
  if (std::fclose(p) != 0 || !ok_pub) return fail(why, pub_path + ": cannot write the key");
  return true;
}

std::optional<std::string> sign(const std::string& key_path, std::string_view data,
                                std::string* why) {
  FILE* f = std::fopen(key_path.c_str(), "r");
  if (!f) {
    fail(why, key_path + ": " + std::strerror(errno) + " (make a key with `tools/arcsym keygen`)");
    return std::nullopt;
  }
  Pkey key(PEM_read_PrivateKey(f, nullptr, nullptr, nullptr));
  std::fclose(f);
  if (!key || EVP_PKEY_get_base_id(key.get()) != EVP_PKEY_ED25519) {
    fail(why, key_path + ": not an Ed25519 private key in PEM");
    return std::nullopt;
  }
  std::unique_ptr<EVP_MD_CTX, MdCtxFree> ctx(EVP_MD_CTX_new());
  std::string sig(64, '\0');
  std::size_t len = sig.size();
  if (!ctx || EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, key.get()) != 1 ||
      EVP_DigestSign(ctx.get(), reinterpret_cast<unsigned char*>(sig.data()), &len,
                     reinterpret_cast<const unsigned char*>(data.data()), data.size()) != 1) {
    fail(why, "signing failed: " + openssl_error());
    return std::nullopt;
  }
  sig.resize(len);
  return sig;
}

bool verify(std::string_view pub_pem, std::string_view data, std::string_view sig,
            std::string* why) {
  Pkey key = public_key_from(pub_pem);
  if (!key || EVP_PKEY_get_base_id(key.get()) != EVP_PKEY_ED25519)
    return fail(why, "the trusted key is not an Ed25519 public key");
  std::unique_ptr<EVP_MD_CTX, MdCtxFree> ctx(EVP_MD_CTX_new());
  if (!ctx || EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, key.get()) != 1)
    return fail(why, "verification set-up failed: " + openssl_error());
  const int rc =
      EVP_DigestVerify(ctx.get(), reinterpret_cast<const unsigned char*>(sig.data()), sig.size(),
                       reinterpret_cast<const unsigned char*>(data.data()), data.size());
  ERR_clear_error();
  if (rc != 1) return fail(why, "signature does not verify against the trusted key");
  return true;
}

std::optional<std::string> key_fingerprint(std::string_view pub_pem) {
  Pkey key = public_key_from(pub_pem);
  if (!key) return std::nullopt;
  unsigned char* der = nullptr;
  const int n = i2d_PUBKEY(key.get(), &der);
  if (n <= 0) return std::nullopt;
  Sha256 h;
  h.update(der, static_cast<std::size_t>(n));
  OPENSSL_free(der);
  return h.hex();
}

}  // namespace arcsym::fwupdate
