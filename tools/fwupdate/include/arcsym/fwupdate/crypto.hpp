#pragma once
// SHA-256 and Ed25519 signatures, through OpenSSL's EVP interface (Debian's libssl). Nothing
// cryptographic is implemented here: these are thin, error-reporting wrappers.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

typedef struct evp_md_ctx_st EVP_MD_CTX;

namespace arcsym::fwupdate {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t n);
  /// Lower-case hex of the digest; the object is spent afterwards.
  std::string hex();

 private:
  EVP_MD_CTX* ctx_;
};

/// SHA-256 of a whole file, hex; nullopt and `why` when unreadable.
std::optional<std::string> sha256_file(const std::string& path, std::string* why = nullptr);

/// Writes a new Ed25519 key pair: `key_path` (PKCS#8 PEM, mode 0600) and `pub_path` (PEM).
/// Refuses to overwrite either file.
bool generate_keypair(const std::string& key_path, const std::string& pub_path, std::string* why);

/// Ed25519 signature (64 bytes) of `data` with the private key in PEM file `key_path`.
std::optional<std::string> sign(const std::string& key_path, std::string_view data,
                                std::string* why);

/// True when `sig` is a valid Ed25519 signature of `data` under public key `pub_pem` (PEM text).
bool verify(std::string_view pub_pem, std::string_view data, std::string_view sig,
            std::string* why);

/// The public key's SHA-256 fingerprint (of its DER encoding), hex; nullopt if unreadable.
std::optional<std::string> key_fingerprint(std::string_view pub_pem);

}  // namespace arcsym::fwupdate
