# help: install the Debian 12 packages the project needs (idempotent; needs root or sudo)
ARCSYM_PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libnlopt-cxx-dev
  gnuplot-nox can-utils qemu-system-x86 qemu-utils busybox-static rt-tests cpio kmod xz-utils
  valgrind libssl-dev libarchive-dev zlib1g-dev liburdfdom-dev libkdl-parser-dev
  tshark clang-16 libfuzzer-16-dev libclang-rt-16-dev doxygen
  ovmf grub-efi-amd64-bin grub-common mtools dosfstools fdisk
  rauc rauc-service squashfs-tools dbus-daemon dbus-bin
)

cmd_setup() {
  local missing=()
  local p
  for p in "${ARCSYM_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "setup: all ${#ARCSYM_PACKAGES[@]} packages present"
    return 0
  fi
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  log "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    >/dev/null || die "apt-get install failed for: ${missing[*]}"
  log "setup: done"
}
