# Sourced by tools/arcsym.d/target-image.sh: the Debian kernel of the Linux target.
# shellcheck shell=bash
#
# The target runs Debian's own kernel (this host's and CI's kernels have no CAN), taken from the
# versioned package that the linux-image-amd64 metapackage names. The .deb and its unpacked tree
# are cached per package name in the user's cache directory, so a fresh clone on the same machine
# (CI) downloads nothing, and a second run never touches the network. Nothing is installed.

# Cache root for everything downloaded for the target.
# Without a HOME (some CI environments), the cache falls back to build/, inside the clone.
target_cache_dir() {
  if [ -n "${XDG_CACHE_HOME:-}" ]; then
    printf '%s\n' "$XDG_CACHE_HOME/arcsym/target"
  elif [ -n "${HOME:-}" ]; then
    printf '%s\n' "$HOME/.cache/arcsym/target"
  else
    printf '%s\n' "$ARCSYM_ROOT/build/cache/arcsym/target"
  fi
}

# Print the versioned kernel package, e.g. linux-image-6.1.0-58-amd64.
# ARCSYM_TARGET_KERNEL pins it (and skips apt entirely); otherwise ask apt's metapackage, and if
# apt's lists are unusable, fall back to the newest kernel already in the cache.
target_kernel_package() {
  if [ -n "${ARCSYM_TARGET_KERNEL:-}" ]; then
    printf '%s\n' "$ARCSYM_TARGET_KERNEL"
    return 0
  fi
  # apt-cache takes over a second; remember its answer until apt's lists change.
  local memo lists_mtime pkg
  memo="$(target_cache_dir)/resolved-kernel"
  lists_mtime=$(stat -c %Y /var/lib/apt/lists 2>/dev/null || echo none)
  if [ -f "$memo" ] && [ "$(cut -d' ' -f1 "$memo")" = "$lists_mtime" ]; then
    cut -d' ' -f2 "$memo"
    return 0
  fi
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n1) || true
  if [ -z "$pkg" ] && [ "$(id -u)" -eq 0 ]; then
    # Fresh machines ship without apt lists; refreshing them is what `apt-get install` needs too.
    log "target-image: apt knows no linux-image-amd64 yet; running apt-get update"
    apt-get update -qq >/dev/null 2>&1 || true
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
      sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n1) || true
  fi
  if [ -z "$pkg" ]; then
    pkg=$(find "$(target_cache_dir)" -mindepth 3 -maxdepth 3 -path '*/linux-image-*-amd64/root/.complete' \
      2>/dev/null | sed 's|/root/.complete$||; s|.*/||' | sort -V | tail -n1) || true
    [ -n "$pkg" ] || die "target-image: apt-cache cannot resolve linux-image-amd64 and no kernel is cached (run 'apt-get update', or set ARCSYM_TARGET_KERNEL=linux-image-6.1.0-N-amd64)"
    log "target-image: apt cannot resolve linux-image-amd64; using cached $pkg"
  else
    mkdir -p "$(target_cache_dir)"
    lists_mtime=$(stat -c %Y /var/lib/apt/lists 2>/dev/null || echo none)
    printf '%s %s\n' "$lists_mtime" "$pkg" >"$memo"
  fi
  printf '%s\n' "$pkg"
}

# Make sure the kernel package is downloaded and unpacked; print the unpacked tree's path.
# Layout: <cache>/<pkg>/<pkg>_<version>_amd64.deb and <cache>/<pkg>/root/ (dpkg -x output).
target_kernel_fetch() {
  local pkg=$1
  local dir
  dir="$(target_cache_dir)/$pkg"
  if [ -f "$dir/root/.complete" ]; then
    printf '%s\n' "$dir/root"
    return 0
  fi
  mkdir -p "$dir"
  local deb
  deb=$(find "$dir" -maxdepth 1 -name "${pkg}_*.deb" | sort -V | tail -n1)
  if [ -z "$deb" ]; then
    command -v apt-get >/dev/null || die "target-image: apt-get not found; this needs a Debian host"
    log "target-image: downloading $pkg (about 70 MB, once)"
    # apt-get download writes into the current directory; a partial file must not look complete,
    # so download into a scratch directory and move the result.
    local tmp="$dir/download.tmp"
    rm -rf "$tmp" && mkdir -p "$tmp"
    local err
    if ! err=$(cd "$tmp" && apt-get download -q "$pkg" 2>&1 >/dev/null); then
      rm -rf "$tmp"
      rmdir "$dir" 2>/dev/null || true
      local first
      first=$(printf '%s\n' "$err" | grep -m1 -E '^(E|Err):' || printf '%s\n' "${err%%$'\n'*}")
      case "$err" in
        *"Unable to locate"*|*"find any package"*)
          die "target-image: apt-get download failed: no package $pkg in apt's lists (run 'apt-get update')" ;;
        *"connect"*|*"resolv"*|*"Connection"*|*"timed out"*|*"unreachable"*)
          die "target-image: apt-get download failed: no network to the Debian archive ($first)" ;;
        *)
          die "target-image: apt-get download failed: $first" ;;
      esac
    fi
    deb=$(find "$tmp" -maxdepth 1 -name "${pkg}_*.deb" | head -n1)
    [ -n "$deb" ] || die "target-image: apt-get download of $pkg produced no .deb"
    mv "$deb" "$dir/" && rm -rf "$tmp"
    deb="$dir/$(basename "$deb")"
  fi
  log "target-image: unpacking $(basename "$deb") (dpkg -x, nothing is installed)"
  rm -rf "$dir/root"
  dpkg -x "$deb" "$dir/root" || die "target-image: dpkg -x failed on $deb (corrupt download? delete $dir)"
  touch "$dir/root/.complete"
  # A new kernel supersedes the old ones: drop their ~500 MB each from the cache.
  find "$(target_cache_dir)" -mindepth 1 -maxdepth 1 -type d -name 'linux-image-*-amd64' \
    ! -name "$pkg" -exec rm -rf {} +
  printf '%s\n' "$dir/root"
}

# Print the kernel release (directory name under lib/modules) of an unpacked tree.
target_kernel_release() {
  local root=$1 rel
  rel=$(find "$root/lib/modules" -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | head -n1)
  [ -n "$rel" ] || die "target-image: no lib/modules/<release> in $root"
  printf '%s\n' "$rel"
}

# Print, one a line in load order, the paths (relative to lib/modules/<release>) of the named
# modules and of everything they depend on. The package ships no modules.dep (depmod makes it at
# install time), so read each module's own "depends=" from its .modinfo section instead: no kmod
# needed on the host. Module names treat '-' and '_' alike, as the kernel does.
target_module_closure() {
  local moddir=$1
  shift
  local -A path_of=() seen=()
  local f name
  while IFS= read -r f; do
    name=${f##*/}
    name=${name%.ko}
    path_of[${name//-/_}]=$f
  done < <(cd "$moddir" && find kernel -name '*.ko')
  local -a order=()
  _target_module_visit() {
    local key=${1//-/_}
    [ -z "${seen[$key]:-}" ] || return 0
    seen[$key]=1
    local rel=${path_of[$key]:-}
    # Not a module file: it is built into the kernel (modules.builtin) or simply does not exist.
    if [ -z "$rel" ]; then
      grep -qE "/${key//_/[-_]}\.ko$" "$moddir/modules.builtin" ||
        die "target-image: kernel module '$1' is neither in the package nor built in"
      return 0
    fi
    local deps dep
    deps=$(tr '\0' '\n' <"$moddir/$rel" | sed -n 's/^depends=//p' | head -n1)
    for dep in ${deps//,/ }; do
      _target_module_visit "$dep"
    done
    order+=("$rel")
  }
  local m
  for m in "$@"; do
    _target_module_visit "$m"
  done
  unset -f _target_module_visit
  printf '%s\n' "${order[@]}"
}

# Print the path of the uncompressed kernel (ELF vmlinux) of an unpacked tree, making it once.
# Why: Debian's bzImage is xz-compressed, and decompressing it under TCG takes ~2.7 s of every
# boot; qemu boots the ELF directly through its PVH entry note (CONFIG_PVH=y), so the target
# reaches /init in half the time. The xz stream starts at the first xz magic in the bzImage.
# Prints nothing if that fails; the caller then boots the bzImage.
target_kernel_vmlinux() {
  local root=$1 krel=$2
  local out="$root/boot/vmlinux-$krel"
  if [ ! -s "$out" ]; then
    local bz="$root/boot/vmlinuz-$krel" off
    off=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$bz" | head -n1 | cut -d: -f1) || true
    [ -n "$off" ] || return 0
    # xz complains about the bzImage's trailing bytes after the stream; the ELF is complete.
    command -v xz >/dev/null || return 0
    tail -c +"$((off + 1))" "$bz" | xz -dc 2>/dev/null >"$out.tmp" || true
    if [ "$(head -c 4 "$out.tmp" 2>/dev/null | od -An -c | tr -d ' ')" != '177ELF' ]; then
      rm -f "$out.tmp"
      return 0
    fi
    mv "$out.tmp" "$out"
  fi
  printf '%s\n' "$out"
}
