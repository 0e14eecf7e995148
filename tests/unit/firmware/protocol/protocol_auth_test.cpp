// The intake's authentication primitives: SHA-256 and HMAC-SHA256 against RFC 4231's vectors and
// against OpenSSL's libcrypto (an independent implementation) on random inputs; the key file's
// checks; a sealed frame opens only with its key, its sender and its bytes.
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "arcsym/firmware/protocol_auth.hpp"

namespace arcsym::firmware::protocol {
namespace {

std::string hex(const Digest& d) {
  std::string s;
  char b[3];
  for (std::uint8_t x : d) {
    std::snprintf(b, sizeof b, "%02x", x);
    s += b;
  }
  return s;
}

Digest hmac_of(const std::vector<std::uint8_t>& key, const std::vector<std::uint8_t>& msg) {
  return hmac_sha256(HmacKey(key.data(), key.size()), msg.data(), msg.size());
}

TEST(Sha256, MatchesFips180Examples) {
  Sha256 a;
  a.update(reinterpret_cast<const std::uint8_t*>("abc"), 3);
  EXPECT_EQ(hex(a.finish()), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 e;
  EXPECT_EQ(hex(e.finish()), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(HmacSha256, MatchesRfc4231) {
  // Test case 1: key 20 x 0x0b, "Hi There".
  EXPECT_EQ(
      hex(hmac_of(std::vector<std::uint8_t>(20, 0x0b), {'H', 'i', ' ', 'T', 'h', 'e', 'r', 'e'})),
      "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  // Test case 6: a 131-byte key (hashed first), a 54-byte message.
  const std::string m6 = "Test Using Larger Than Block-Size Key - Hash Key First";
  EXPECT_EQ(hex(hmac_of(std::vector<std::uint8_t>(131, 0xaa),
                        std::vector<std::uint8_t>(m6.begin(), m6.end()))),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
}

TEST(HmacSha256, AgreesWithLibcryptoOnRandomKeysAndMessages) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> key(rng() % 150), msg(rng() % 5000);
    for (auto& b : key) b = static_cast<std::uint8_t>(rng());
    for (auto& b : msg) b = static_cast<std::uint8_t>(rng());
    Digest want{};
    unsigned int len = 0;
    HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), msg.data(), msg.size(),
         want.data(), &len);
    ASSERT_EQ(len, 32u);
    // Split the message across parts too: the result must not depend on how it is fed.
    const std::size_t cut = msg.empty() ? 0 : rng() % msg.size();
    const HmacKey k(key.data(), key.size());
    EXPECT_EQ(hex(hmac_sha256(k, msg.data(), cut, msg.data() + cut, msg.size() - cut)), hex(want))
        << "key " << key.size() << " bytes, message " << msg.size();
  }
}

class KeyFileTest : public ::testing::Test {
 protected:
  void write(const char* text, mode_t mode) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    ::chmod(path.c_str(), mode);
  }
  void TearDown() override { ::unlink(path.c_str()); }
  std::string path = ::testing::TempDir() + "intake-key-test-" + std::to_string(::getpid());
  const char* good = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f\n";
};

TEST_F(KeyFileTest, AKeyOnlyTheOwnerReadsIsLoaded) {
  write(good, 0600);
  IntakeKey k;
  char err[320] = "";
  ASSERT_TRUE(load_key_file(path.c_str(), k, err, sizeof err)) << err;
  EXPECT_TRUE(k.set);
  EXPECT_EQ(k.bytes[0], 0x00);
  EXPECT_EQ(k.bytes[31], 0x1f);
}

TEST_F(KeyFileTest, AKeyGroupOrOthersCanReadIsRefusedSayingSo) {
  for (mode_t mode : {0640, 0604, 0644, 0660}) {
    write(good, mode);
    IntakeKey k;
    char err[320] = "";
    EXPECT_FALSE(load_key_file(path.c_str(), k, err, sizeof err)) << std::oct << mode;
    EXPECT_NE(std::string(err).find("chmod 600"), std::string::npos) << err;
  }
}

TEST_F(KeyFileTest, AFileThatIsNotOneKeyIsRefused) {
  for (const char* text :
       {"", "00", "zz0102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f",
        "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f00"}) {
    write(text, 0600);
    IntakeKey k;
    char err[320] = "";
    EXPECT_FALSE(load_key_file(path.c_str(), k, err, sizeof err)) << text;
    EXPECT_NE(std::string(err).find("64 hex digits"), std::string::npos) << err;
  }
  IntakeKey k;
  char err[320] = "";
  EXPECT_FALSE(load_key_file("/nonexistent/intake.key", k, err, sizeof err));
}

TEST(SealedFrame, OpensOnlyWithItsKeySenderAndBytes) {
  IntakeKey key;
  key.bytes.fill(3);
  key.set = true;
  std::array<std::uint8_t, kNonceSize> nc{}, ns{};
  nc.fill(1);
  ns.fill(2);
  const HmacKey s = session_key(key, nc.data(), ns.data());
  const std::uint8_t payload[4] = {1, 2, 3, 4};
  std::uint8_t f[kMaxFrame];
  const std::size_t n = seal_frame(s, Role::client, MsgType::start, 9, payload, 4, f, sizeof f);
  ASSERT_EQ(n, kHeaderSize + 4 + kMacSize + kCrcSize);
  const Decoded d = decode_frame(f, n);  // an ordinary frame to the decoder
  ASSERT_EQ(d.status, DecodeStatus::ok);
  std::size_t len = 0;
  EXPECT_TRUE(open_frame(s, Role::client, d, len));
  EXPECT_EQ(len, 4u);
  EXPECT_FALSE(open_frame(s, Role::server, d, len));  // reflected back: the wrong sender
  ns[0] = 9;                                          // another connection's nonce
  EXPECT_FALSE(open_frame(session_key(key, nc.data(), ns.data()), Role::client, d, len));
  Decoded changed = d;
  changed.header.sequence = 10;  // the sequence is covered
  EXPECT_FALSE(open_frame(s, Role::client, changed, len));
  // The proofs differ by role, so one side's proof is never the other's.
  EXPECT_NE(hex(auth_proof(key, Role::client, nc.data(), ns.data())),
            hex(auth_proof(key, Role::server, nc.data(), ns.data())));
}

}  // namespace
}  // namespace arcsym::firmware::protocol
