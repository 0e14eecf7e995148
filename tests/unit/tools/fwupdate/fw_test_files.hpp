#pragma once
// Scratch files for the fwupdate tests: a fresh temporary directory per test, small parts, and a
// signed bundle made from them.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "arcsym/fwupdate/bundle.hpp"
#include "arcsym/fwupdate/crypto.hpp"
#include "arcsym/fwupdate/deploy.hpp"
#include "arcsym/fwupdate/disk.hpp"

namespace fwtest {

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (std::filesystem::temp_directory_path() / "fwupdate-test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir = tmpl;
    std::string why;
    ASSERT_TRUE(arcsym::fwupdate::generate_keypair(path("key.key"), path("key.pub"), &why)) << why;
    ASSERT_TRUE(arcsym::fwupdate::generate_keypair(path("other.key"), path("other.pub"), &why));
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  std::string path(const std::string& name) const { return (dir / name).string(); }

  static void write_file(const std::string& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  }
  static std::string read_file(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }

  /// A bundle of two small parts, signed with `key`; returns its path.
  std::string make_bundle(const std::string& name, const std::string& version,
                          const std::string& compatible = "arcsym-test",
                          const std::string& key = "key.key", std::size_t part_bytes = 5000) {
    namespace fw = arcsym::fwupdate;
    std::string kernel(part_bytes, 'k'), rootfs(part_bytes * 2, 'r');
    for (std::size_t i = 0; i < kernel.size(); ++i)
      kernel[i] = static_cast<char>(i * 7 + version[0]);
    write_file(path(name + ".kernel"), kernel);
    write_file(path(name + ".rootfs"), rootfs);
    fw::Manifest m;
    m.compatible = compatible;
    m.version = version;
    m.build_id = "test";
    m.created = 1;
    m.parts = {{"kernel", kernel.size(), *fw::sha256_file(path(name + ".kernel"))},
               {"rootfs", rootfs.size(), *fw::sha256_file(path(name + ".rootfs"))}};
    const std::string text = fw::format_manifest(m);
    std::string why;
    const auto sig = fw::sign(path(key), text, &why);
    EXPECT_TRUE(sig) << why;
    EXPECT_TRUE(fw::write_bundle(
        path(name), text, *sig,
        {{"kernel", path(name + ".kernel")}, {"rootfs", path(name + ".rootfs")}}, 1, &why))
        << why;
    return path(name);
  }

  /// disk.img: target "arcsym-test", slots of 1 MiB, trusting key.pub, v1.0.0 good in slot A.
  void make_disk() {
    namespace fw = arcsym::fwupdate;
    fw::DiskOptions o;
    o.out_path = path("disk.img");
    o.pubkey_path = path("key.pub");
    o.compatible = "arcsym-test";
    o.slot_size = 1 << 20;
    o.initial_bundle = make_bundle("v1.bundle", "1.0.0");
    const fw::Result r = fw::create_disk(o);
    ASSERT_EQ(r.outcome, fw::Outcome::ok) << r.message;
  }

  /// disk.img's boot record as a reader finds it.
  arcsym::fwupdate::BootRecord record() {
    arcsym::fwupdate::Disk d;
    EXPECT_TRUE(d.open(path("disk.img"), false));
    auto r = d.read_record();
    EXPECT_TRUE(r) << d.error();
    return r ? *r : arcsym::fwupdate::BootRecord{};
  }

  std::filesystem::path dir;
};

}  // namespace fwtest
