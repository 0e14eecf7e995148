#include <fcntl.h>
#include <unistd.h>

#include "fw_test_files.hpp"

namespace fw = arcsym::fwupdate;

namespace {

class Bundle : public fwtest::ScratchDir {
 protected:
  std::optional<fw::BundleContents> read(const std::string& bundle, const std::string& pub,
                                         std::string* why, const std::string& extract = "") {
    const int fd = ::open(bundle.c_str(), O_RDONLY);
    EXPECT_GE(fd, 0);
    const std::string pem = pub.empty() ? "" : read_file(path(pub));
    auto c = fw::read_bundle({fd, 0, std::filesystem::file_size(bundle)}, pem, extract, why);
    ::close(fd);
    return c;
  }
  void flip(const std::string& p, std::size_t offset) {
    std::string b = read_file(p);
    b[offset] = static_cast<char>(b[offset] ^ 0x20);
    write_file(p, b);
  }
};

}  // namespace

TEST_F(Bundle, ASignedBundleVerifiesAndExtracts) {
  const std::string b = make_bundle("v1.bundle", "1.0.0");
  std::string why;
  std::filesystem::create_directory(path("out"));
  const auto c = read(b, "key.pub", &why, path("out"));
  ASSERT_TRUE(c) << why;
  EXPECT_TRUE(c->signature_checked);
  EXPECT_EQ(c->manifest.version, "1.0.0");
  EXPECT_EQ(read_file(path("out/kernel")), read_file(path("v1.bundle.kernel")));
  EXPECT_EQ(read_file(path("out/rootfs")), read_file(path("v1.bundle.rootfs")));
}

TEST_F(Bundle, TheSameInputsGiveTheSameBytes) {
  const std::string a = read_file(make_bundle("a.bundle", "1.0.0"));
  const std::string b = read_file(make_bundle("b.bundle", "1.0.0"));
  EXPECT_EQ(a, b);  // Ed25519 is deterministic, the tar has fixed owners and times
}

TEST_F(Bundle, AChangedPartByteIsCaught) {
  const std::string b = make_bundle("v1.bundle", "1.0.0");
  // The rootfs data: the last member, its data ends before the tar's closing blocks.
  const std::string bytes = read_file(b);
  const std::size_t at = bytes.rfind(std::string(100, 'r'));
  ASSERT_NE(at, std::string::npos);
  flip(b, at);
  std::string why;
  std::filesystem::create_directory(path("out"));
  EXPECT_FALSE(read(b, "key.pub", &why, path("out")));
  EXPECT_NE(why.find("part 'rootfs' does not match its SHA-256"), std::string::npos) << why;
  EXPECT_FALSE(std::filesystem::exists(path("out/rootfs")));  // nothing unverified is left
}

TEST_F(Bundle, AChangedManifestByteBreaksTheSignature) {
  const std::string b = make_bundle("v1.bundle", "1.0.0");
  std::string bytes = read_file(b);
  bytes[bytes.find("version 1.0.0") + 12] = '1';  // claims 1.0.1
  write_file(b, bytes);
  std::string why;
  EXPECT_FALSE(read(b, "key.pub", &why));
  EXPECT_NE(why.find("signature check failed"), std::string::npos) << why;
  // Inspection without a key sees the (altered) manifest but says nothing was verified.
  const auto c = read(b, "", &why);
  ASSERT_TRUE(c) << why;
  EXPECT_FALSE(c->signature_checked);
  EXPECT_EQ(c->manifest.version, "1.0.1");
}

TEST_F(Bundle, AnotherKeyIsRefused) {
  const std::string b = make_bundle("v1.bundle", "1.0.0", "arcsym-test", "other.key");
  std::string why;
  EXPECT_FALSE(read(b, "key.pub", &why));
  EXPECT_NE(why.find("signature check failed"), std::string::npos) << why;
  EXPECT_TRUE(read(b, "other.pub", &why)) << why;
}

TEST_F(Bundle, ATruncatedBundleIsRefused) {
  const std::string b = make_bundle("v1.bundle", "1.0.0");
  const std::string bytes = read_file(b);
  write_file(b, bytes.substr(0, bytes.size() / 2));
  std::string why;
  EXPECT_FALSE(read(b, "key.pub", &why));
  EXPECT_FALSE(why.empty());
}

TEST_F(Bundle, KeysAreNeverOverwritten) {
  std::string why;
  EXPECT_FALSE(fw::generate_keypair(path("key.key"), path("new.pub"), &why));
  EXPECT_NE(why.find("refusing to overwrite"), std::string::npos) << why;
  EXPECT_EQ(std::filesystem::status(path("key.key")).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}
