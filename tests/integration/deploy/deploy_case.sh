#!/usr/bin/env bash
# One case of the flash-style deploy tests (see CMakeLists.txt beside this file).
# usage: deploy_case.sh SOURCE_ROOT ARTIFACT_DIR CASE
#   bundles          the fixture: test keys, CAs and the bundles the cases use
#   reproducible     the same source, released twice, gives byte-identical slot images and
#                    RAUC bundles whose payloads are byte-identical
#   tampered         deploy to a disk (host): a changed byte (image, manifest), a wrong key,
#                    another target, an older version, a bundle too big for a slot: each
#                    refused, the disk unchanged
#   power_cut        deploy to a disk: the writer killed at random offsets, three times: the
#                    disk boots v1 each time; an uninterrupted deploy afterwards still works
#   live_update      the target runs v1; its RAUC refuses a tampered, a truncated, a foreign
#                    CA's, another target's, an older bundle and one whose slot image another
#                    key sealed, then installs v2 signed by a rotated key; the next boot runs v2
#   rauc_power_cut   the target's RAUC writing B, qemu killed at a random moment of the copy,
#                    twice: each time the disk boots v1; a whole install afterwards works
# The boots are the disk's own chain (qemu gets OVMF and the disk; GRUB chooses and counts):
#   good_update      v1 -> v2: GRUB boots B on its first try, B passes and becomes good
#   health_rollback  v2 failing its health check: GRUB's next choice is A
#   boot_count       v2 whose init dies (panic, reboot) twice: GRUB gives B up, boots A
#   corrupted_slot   v2 whose signature rotted on the disk after the deploy: GRUB boots it,
#                    its own check refuses it before the health check, GRUB's next choice is A
#   boot_hang        v2 whose health check hangs: the guest's watchdog resets the machine and
#                    GRUB, its one try spent, boots A
set -uo pipefail
root=$1 dir=$2 case=$3
arcsym="$root/tools/arcsym"
fw="$root/build/release/tools/fwupdate/arcsym-fw"
fix="$dir/fixture"
export ARCSYM_SIGNING_KEY="$fix/key" ARCSYM_CA_DIR="$fix/ca"
out="$dir/$case"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
finish() { [ $fail -eq 0 ] && echo "deploy.$case: passed" || echo "deploy.$case: FAILED (artifacts: $out)"; exit $fail; }
status_raw() { "$fw" status --disk "$1" --raw; }
record_has() { status_raw "$1" | grep -qxF -- "$2"; }
# env_has NAME=VALUE: GRUB's environment block on the case's disk says so.
env_has() { (ARCSYM_ROOT=$root; die() { echo "$*" >&2; return 1; }; source "$root/tools/target/bootloader.sh"; boot_env_list "$out/disk.img") | grep -qxF -- "$1"; }
# rauc_wrap SLOT-IMAGE COMPATIBLE VERSION OUT: a RAUC bundle around a slot image, signed by the
# fixture CA's "release" signer (what tools/arcsym release does, for hand-made images).
rauc_wrap() {
  local w
  w=$(mktemp -d) && mkdir "$w/c" && cp "$1" "$w/c/slot.img" &&
    printf '[update]\ncompatible=%s\nversion=%s\n\n[bundle]\nformat=plain\n\n[image.rootfs]\nfilename=slot.img\n' \
      "$2" "$3" >"$w/c/manifest.raucm" &&
    rm -f "$4" && rauc bundle --cert "$fix/ca/release.cert.pem" --key "$fix/ca/release.key.pem" \
      "$w/c" "$4" >/dev/null 2>&1
  local rc=$?
  rm -rf "$w"
  return $rc
}
# raucb_payload_sha FILE: SHA-256 of a RAUC bundle without its signature (the squashfs: the
# file minus the CMS signature and the signature's 8-byte big-endian size at the end).
raucb_payload_sha() {
  local size sig
  size=$(stat -c %s "$1")
  sig=$(tail -c 8 "$1" | od -An -tx1 | tr -d ' \n')
  head -c $((size - 8 - 16#$sig)) "$1" | sha256sum | cut -d' ' -f1
}
# after_cut K: what a power cut during the write of B must leave: the record never offers B
# (still `writing`), A good, nothing on trial; GRUB's block has B off its list, and the next
# boot runs 1.0.0 from A, healthy.
after_cut() {
  check "cut $1: the record still names A good, tries nothing, B writing" \
    "record_has '$out/disk.img' 'good A' && record_has '$out/disk.img' 'try none' && record_has '$out/disk.img' 'slot B state writing'"
  "$arcsym" target-boot --disk "$out/disk.img" --boots 2 >"$out/boot-$1.log" 2>&1
  local rc=$?
  grep -E 'GRUB|target-boot|health check|VERSION' "$out/boot-$1.log"
  check "cut $1: GRUB never offers B; the disk boots 1.0.0 from slot A, healthy" \
    "[ $rc -eq 0 ] && env_has B_OK=0 && grep -q 'GRUB: booting slot A, try 1 of 3' '$out/boot-$1.log' && ! grep -q 'GRUB: booting slot B' '$out/boot-$1.log' && grep -qx 'VERSION=1.0.0' '$out/boot-$1.log'"
}
# serve_install LOG [TARGET-BOOT OPTION...]: boots the case's disk with the install service on
# guest port 5556, forwarded from 127.0.0.1:$port, in the background ($target); returns once
# the service answers STATUS (saved in remote-status.txt), 1 if it never does.
serve_install() {
  local log=$1
  shift
  "$arcsym" target-boot --disk "$out/disk.img" --boots 1 --fwd "$port:5556" "$@" -- \
    arcsym-bootctl serve-install --seconds 300 >"$log" 2>&1 &
  target=$!
  for _ in $(seq 1 240); do
    "$fw" status --to "127.0.0.1:$port" >"$out/remote-status.txt" 2>/dev/null && return 0
    kill -0 $target 2>/dev/null || return 1
    sleep 0.5
  done
  return 1
}
fresh_disk() { # fresh_disk NAME: a disk with v1 in slot A, good
  "$arcsym" target-disk --out "$out/$1" --bundle "$fix/v1.bundle" --force >/dev/null
}

if [ "$case" = bundles ]; then
  rm -rf "$fix" && mkdir -p "$fix"
  "$arcsym" keygen --out "$fix/key" && "$arcsym" keygen --out "$fix/other-key" || exit 1
  # The update CA with two signers (the second: a rotated key), and a CA the targets do not know.
  "$arcsym" ca init && "$arcsym" ca issue release && "$arcsym" ca issue rotated || exit 1
  ARCSYM_CA_DIR="$fix/other-ca" "$arcsym" ca init && ARCSYM_CA_DIR="$fix/other-ca" "$arcsym" ca issue release || exit 1
  "$arcsym" release --version 1.0.0 --out "$fix/v1.bundle" || exit 1
  "$arcsym" release --version 1.0.0 --out "$fix/v1-again.bundle" || exit 1
  "$arcsym" release --version 2.0.0 --out "$fix/v2.bundle" || exit 1
  "$arcsym" release --version 0.9.0 --out "$fix/v0.9.bundle" || exit 1
  sed 's|^interface = .*|interface = "can7"      # no such interface on the target|' \
    "$root/firmware/target/weldctl.toml" >"$fix/badcan.toml"
  "$arcsym" release --version 2.0.0 --config "$fix/badcan.toml" --out "$fix/v2-badcan.bundle" || exit 1
  # Hand-made bundles, signed with the same key: one whose init dies at once (the kernel
  # panics and reboots), one for another target.
  mkdir -p "$fix/parts" && tar -xf "$fix/v1.bundle" -C "$fix/parts" kernel rootfs || exit 1
  # broken_rootfs NAME INIT-SCRIPT [FILE]: the v1 root file system with another /init (or FILE).
  broken_rootfs() {
    mkdir -p "$fix/$1-root"
    (cd "$fix/$1-root" && gzip -dc "$fix/parts/rootfs" | cpio -id --quiet 2>/dev/null)
    printf '%s' "$2" >"$fix/$1-root/${3:-init}"
    (cd "$fix/$1-root" && find . | LC_ALL=C sort | cpio -o -H newc --owner 0:0 --quiet | gzip -n) \
      >"$fix/$1-rootfs.cpio.gz"
    rm -rf "$fix/$1-root"
  }
  broken_rootfs panic $'#!/bin/sh\necho "arcsym-init: broken on purpose"\nexit 1\n'
  broken_rootfs hang $'#!/bin/sh\necho "arcsym-init: hanging on purpose"\nwhile :; do sleep 1; done\n'
  # The real init, whose health check never returns: a boot stuck after the watchdog is armed.
  broken_rootfs stuck $'#!/bin/sh\necho "health: stuck on purpose"\nwhile :; do sleep 1; done\n' etc/arcsym/health-check
  common=(--kernel "$fix/parts/kernel" --build-id test --created 0 --key "$fix/key.key")
  for b in panic hang stuck; do
    "$fw" bundle "${common[@]}" --rootfs "$fix/$b-rootfs.cpio.gz" --version 2.0.0 \
      --compatible arcsym-puma560-qemu-x86_64 --out "$fix/v2-$b.bundle" || exit 1
  done
  "$fw" bundle "${common[@]}" --rootfs "$fix/parts/rootfs" --version 3.0.0 \
    --compatible some-other-board --out "$fix/other-target.bundle" || exit 1
  # RAUC bundles for the installs on the running target: v2 signed by the rotated key, v2
  # signed under the other CA, and (signed properly) another target's slot image and one
  # sealed with a key the disk does not trust.
  "$arcsym" release --version 2.0.0 --signer rotated --out "$fix/v2-rotated.bundle" || exit 1
  ARCSYM_CA_DIR="$fix/other-ca" "$arcsym" release --version 2.0.0 --out "$fix/v2-foreign.bundle" || exit 1
  ARCSYM_SIGNING_KEY="$fix/other-key" "$arcsym" release --version 2.0.0 --out "$fix/v2-wrong-seal.bundle" || exit 1
  rauc_wrap "$fix/other-target.bundle" some-other-board 3.0.0 "$fix/other-target.raucb" || exit 1
  ls -l "$fix"/*.bundle "$fix"/*.raucb
  exit 0
fi

rm -rf "$out" && mkdir -p "$out"
case $case in
  reproducible)
    a=$(sha256sum <"$fix/v1.bundle") b=$(sha256sum <"$fix/v1-again.bundle")
    echo "v1:       $a"
    echo "v1 again: $b"
    check "two releases of the same source are byte-identical" "[ '$a' = '$b' ]"
    "$arcsym" release --version 1.0.0 --out "$out/v1-third.bundle" >/dev/null 2>&1
    check "and a third, made now, too" "[ \"\$(sha256sum <'$out/v1-third.bundle')\" = '$a' ]"
    check "the bundle is a plain tar: manifest, signature, kernel, rootfs" \
      "[ \"\$(tar -tf '$fix/v1.bundle' | tr '\n' ' ')\" = 'manifest manifest.sig kernel rootfs ' ]"
    a=$(raucb_payload_sha "$fix/v1.raucb") b=$(raucb_payload_sha "$fix/v1-again.raucb")
    echo "RAUC bundle payload (squashfs):  $a"
    echo "the same, released again:        $b"
    check "the RAUC bundles of the same source hold byte-identical squashfs payloads" "[ '$a' = '$b' ]"
    check "the RAUC bundle holds the slot image and RAUC's manifest" \
      "[ \"\$(unsquashfs -l '$fix/v1.raucb' 2>/dev/null | sed -n 's|^squashfs-root/||p' | sort | tr '\n' ' ')\" = 'manifest.raucm slot.img ' ]"
    check "its slot image is the slot image, byte for byte" \
      "[ \"\$(unsquashfs -cat '$fix/v1.raucb' slot.img 2>/dev/null | sha256sum)\" = \"\$(sha256sum <'$fix/v1.bundle')\" ]"
    ;;

  tampered)
    fresh_disk disk.img
    before=$(sha256sum <"$out/disk.img")
    # refuse NAME FILE EXPECTED-MESSAGE: deploy exits 3, says why, and the disk is unchanged.
    refuse() {
      local msg rc=0
      msg=$("$fw" deploy "$2" --disk "$out/disk.img" --progress none 2>&1) || rc=$?
      echo "  $1: exit $rc: $msg"
      local said=1
      [ $rc -eq 3 ] && grep -qF -- "$3" <<<"$msg" && said=0
      check "$1: refused (exit 3) with a reason" "[ $said -eq 0 ]"
      check "$1: the disk is byte-identical" "[ \"\$(sha256sum <'$out/disk.img')\" = '$before' ]"
    }
    # One byte in the image (the rootfs part's data), found by its offset inside the tar.
    cp "$fix/v2.bundle" "$out/image-byte.bundle"
    # ustar: each member is a 512-byte header and its data padded to 512 bytes; the rootfs is
    # the fourth member, after manifest, manifest.sig and kernel.
    pad() { echo $(( ($1 + 511) / 512 * 512 )); }
    msize=$(tar -xOf "$out/image-byte.bundle" manifest | wc -c)
    ksize=$(tar -xOf "$out/image-byte.bundle" manifest | awk '$1 == "part" && $2 == "kernel" { print $3 }')
    rsize=$(tar -xOf "$out/image-byte.bundle" manifest | awk '$1 == "part" && $2 == "rootfs" { print $3 }')
    off=$(( 512 + $(pad "$msize") + 512 + 512 + 512 + $(pad "$ksize") + 512 + rsize / 2 ))
    check "the byte to change lies in the rootfs data" \
      "[ \"\$(tar -xOf '$out/image-byte.bundle' rootfs | dd bs=1 skip=$((rsize / 2)) count=16 status=none | od -An -tx1)\" = \"\$(dd if='$out/image-byte.bundle' bs=1 skip=$off count=16 status=none | od -An -tx1)\" ]"
    printf '\xff' | dd of="$out/image-byte.bundle" bs=1 seek="$off" conv=notrunc status=none
    refuse "one byte changed in the rootfs" "$out/image-byte.bundle" "does not match its SHA-256"
    # One byte in the manifest: the version 2.0.0 -> 2.0.1 ("0" at the end of the version line).
    cp "$fix/v2.bundle" "$out/manifest-byte.bundle"
    moff=$(grep -abo 'version 2.0.0' "$out/manifest-byte.bundle" | head -1 | cut -d: -f1)
    printf '1' | dd of="$out/manifest-byte.bundle" bs=1 seek=$((moff + 12)) conv=notrunc status=none
    check "the changed manifest reads 2.0.1" "tar -xOf '$out/manifest-byte.bundle' manifest | grep -q '^version 2.0.1$'"
    refuse "one byte changed in the manifest" "$out/manifest-byte.bundle" "signature check failed"
    # Signed with a key the disk does not trust.
    ARCSYM_SIGNING_KEY="$fix/other-key" "$arcsym" release --version 2.0.0 --out "$out/wrong-key.bundle" >/dev/null 2>&1
    refuse "signed with another key" "$out/wrong-key.bundle" "signature check failed"
    refuse "made for another target" "$fix/other-target.bundle" "is for target 'some-other-board'"
    refuse "older than the good slot" "$fix/v0.9.bundle" "older than the good slot's 1.0.0"
    head -c 100000 "$fix/v2.bundle" >"$out/truncated.bundle"
    refuse "truncated" "$out/truncated.bundle" "refused"
    "$arcsym" target-disk --out "$out/small.img" --slot-mib 8 --force >/dev/null
    rc=0; msg=$("$fw" deploy "$fix/v2.bundle" --disk "$out/small.img" --progress none 2>&1) || rc=$?
    echo "  too big for an 8 MiB slot: exit $rc: $msg"
    check "too big for the slot: refused" "[ $rc -eq 3 ] && grep -q 'does not fit' <<<\"\$msg\""
    # --force allows the downgrade, and only the downgrade.
    rc=0; "$fw" deploy "$fix/v0.9.bundle" --disk "$out/disk.img" --force --progress none >/dev/null 2>&1 || rc=$?
    check "--force allows the downgrade" "[ $rc -eq 0 ] && record_has '$out/disk.img' 'slot B version 0.9.0'"
    ;;


  power_cut)
    fresh_disk disk.img
    total=$(stat -c %s "$fix/v2.bundle")
    mkfifo "$out/progress"
    for k in 1 2 3; do
      # A random offset between 5 % and 95 % of the bundle.
      at=$(( total / 20 + (RANDOM * 32768 + RANDOM) % (total * 9 / 10) ))
      "$fw" deploy "$fix/v2.bundle" --disk "$out/disk.img" --progress lines 2>"$out/progress" >/dev/null &
      pid=$!
      stopped=none
      while read -r tag done _; do
        if [ "$tag" = progress ] && [ "$done" -ge "$at" ]; then
          kill -KILL $pid
          stopped=$done
          break
        fi
      done <"$out/progress"
      wait $pid
      rc=$?
      echo "power cut $k: writer killed (exit $rc) after $stopped of $total bytes (aimed at $at)"
      check "cut $k: the writer died mid-write" "[ $rc -eq 137 ] && [ '$stopped' != none ]"
      after_cut "$k"
    done
    "$arcsym" deploy "$fix/v2.bundle" --disk "$out/disk.img" --progress none
    check "after the cuts, a whole deploy succeeds and puts B on trial, first in GRUB's order" "record_has '$out/disk.img' 'try B' && record_has '$out/disk.img' 'slot B state installed' && env_has ORDER='B A' && env_has B_OK=1 && env_has B_TRY=0"
    "$arcsym" disk-status "$out/disk.img"
    ;;




  live_update)
    # The target runs v1 (booted from its disk, healthy) and RAUC installs over the network:
    # every unfit bundle refused on the device with nothing written, then v2 signed by a
    # rotated key under the same CA installs, and the next boot runs it.
    fresh_disk disk.img
    slot_b_sha() { dd if="$out/disk.img" bs=1M skip=$(( $(status_raw "$out/disk.img" | sed -n 's/^slot B offset //p') / 1048576 )) count=64 status=none | sha256sum; }
    b_before=$(slot_b_sha)
    # shellcheck source=tools/target/loopback.sh
    source "$root/tools/target/loopback.sh"
    port=$(loopback_free_port) || exit 1
    up=0; serve_install "$out/serve.log" || up=1
    check "the running target answers STATUS through the forward" "[ $up -eq 0 ] && grep -qx 'good A' '$out/remote-status.txt'"
    # refuse NAME FILE EXPECTED: the target's RAUC (or its handler) refuses, saying why.
    refuse() {
      local msg rc=0
      msg=$("$fw" deploy "$2" --to "127.0.0.1:$port" --progress none 2>&1) || rc=$?
      echo "  $1: exit $rc: $msg"
      local said=1
      [ $rc -eq 3 ] && grep -qF -- "$3" <<<"$msg" && grep -q 'nothing written' <<<"$msg" && said=0
      check "$1: refused on the target (exit 3) with its reason" "[ $said -eq 0 ]"
    }
    # One byte of the payload changed (inside the slot image, past RAUC's manifest).
    cp "$fix/v2.raucb" "$out/tampered.raucb"
    printf '\x5a' | dd of="$out/tampered.raucb" bs=1 seek=$(( $(stat -c %s "$out/tampered.raucb") / 2 )) conv=notrunc status=none
    refuse "one byte changed in the bundle" "$out/tampered.raucb" "signature verification failed"
    head -c $(( $(stat -c %s "$fix/v2.raucb") - 300 )) "$fix/v2.raucb" >"$out/truncated.raucb"
    refuse "truncated" "$out/truncated.raucb" "Invalid bundle format"
    refuse "signed under a CA the target does not trust" "$fix/v2-foreign.raucb" "unable to get local issuer certificate"
    refuse "another target's" "$fix/other-target.raucb" "is for target 'some-other-board'"
    refuse "older than the good slot" "$fix/v0.9.raucb" "older than the good slot's 1.0.0"
    refuse "a slot image sealed with a key the disk does not trust" "$fix/v2-wrong-seal.raucb" \
      "not sealed for this disk: signature check failed"
    rc=0; msg=$("$fw" deploy "$fix/v2.bundle" --to "127.0.0.1:$port" --progress none 2>&1) || rc=$?
    echo "  a slot image instead of a RAUC bundle: exit $rc: $msg"
    check "a slot image instead of a RAUC bundle: refused before sending" "[ $rc -eq 3 ] && grep -q 'not a RAUC bundle' <<<\"\$msg\""
    # The disk file is read while the target runs (qemu writes it through, cache=writethrough).
    check "after the refusals, slot B is byte for byte as before and GRUB's block never offered it" \
      "[ \"\$(slot_b_sha)\" = \"$b_before\" ] && env_has B_OK=0 && record_has '$out/disk.img' 'slot B state empty'"
    rc=0; "$arcsym" deploy "$fix/v2-rotated.raucb" --to "127.0.0.1:$port" --progress lines >"$out/deploy.log" 2>&1 || rc=$?
    grep -v '^progress' "$out/deploy.log"
    fw_rauc_host_conf() { (ARCSYM_ROOT=$root; source "$root/tools/target/fwupdate.sh"; fw_rauc_host_conf "$@"); }
    fw_rauc_host_conf "$fix/ca/ca.cert.pem" >"$out/host.conf"
    check "the rotated v2 is signed by the new signer, under the same CA" \
      "rauc --conf='$out/host.conf' info '$fix/v2-rotated.raucb' 2>/dev/null | grep -A1 '^ 0 Subject: O = arcsym, CN = rotated' | grep -q 'Issuer: O = arcsym, CN = arcsym update CA'"
    check "v2 signed by the rotated key: RAUC on the target verifies it and installs it into B" \
      "[ $rc -eq 0 ] && grep -q 'RAUC installed 2.0.0 into slot B, read back and verified' '$out/deploy.log'"
    wait $target
    rc=$?
    cat "$out/serve.log"
    check "the install service ended after the install (exit 0)" "[ $rc -eq 0 ]"
    check "RAUC copied an image once, for the last bundle" \
      "[ \$(grep -c 'Copying image to rootfs.1\$' '$out/serve.log') -eq 1 ]"
    check "the record, after the target powered off: B on trial; RAUC put B first in GRUB's order" \
      "record_has '$out/disk.img' 'try B' && record_has '$out/disk.img' 'slot B state installed' && env_has ORDER='B A' && env_has B_OK=1 && env_has B_TRY=0"
    check "slot B holds the rotated v2's slot image" "[ \"\$(slot_b_sha)\" != \"$b_before\" ] && record_has '$out/disk.img' \"slot B bundle-sha256 \$(sha256sum <'$fix/v2-rotated.bundle' | cut -d' ' -f1)\""
    "$arcsym" target-boot --disk "$out/disk.img" --boots 2 >"$out/boot.log" 2>&1
    rc=$?
    grep -E 'GRUB|target-boot|health check|VERSION' "$out/boot.log"
    check "the next boot: GRUB runs 2.0.0 from slot B, healthy, and B becomes good" \
      "[ $rc -eq 0 ] && grep -q 'GRUB: booting slot B, try 1 of 3' '$out/boot.log' && grep -qx 'VERSION=2.0.0' '$out/boot.log' && record_has '$out/disk.img' 'good B'"
    ;;

  rauc_power_cut)
    # The target's RAUC writes slot B; the power goes (qemu killed) at a random moment of the
    # copy, twice. Each time the next boot runs 1.0.0 from A, B never offered; then a whole
    # install works. The record still saying B `writing` shows the cut came before RAUC's
    # post-install handler, i.e. during the copy.
    fresh_disk disk.img
    # shellcheck source=tools/target/loopback.sh
    source "$root/tools/target/loopback.sh"
    for k in 1 2 3; do
      port=$(loopback_free_port) || exit 1
      # A slow medium (8 MB/s of writes): RAUC's copy of the 28 MB slot image takes ~3.5 s.
      serve_install "$out/serve-$k.log" --disk-write-bps 8000000
      mkfifo "$out/rauc-$k"
      "$fw" deploy "$fix/v2.raucb" --to "127.0.0.1:$port" --progress lines 2>"$out/rauc-$k" >/dev/null &
      deployer=$!
      if [ $k -lt 3 ]; then
        # Cut at a random moment, 0 to 3 s after RAUC begins copying.
        delay=$(( RANDOM % 3000 ))
        cut=none
        while IFS= read -r line; do
          case "$line" in *"Copying image to rootfs.1"*)
            sleep "$((delay / 1000)).$(printf %03d $((delay % 1000)))"
            # The power: this run's qemu is the one forwarding this port.
            for q in $(pgrep -f "hostfwd=tcp:127.0.0.1:$port-"); do kill -KILL "$q"; done
            cut="$delay ms into the copy"
            break ;;
          esac
        done <"$out/rauc-$k"
        cat "$out/rauc-$k" >/dev/null 2>&1 &
        wait $deployer; wait $target
        echo "power cut $k: qemu killed $cut"
        check "cut $k: qemu died during RAUC's copy" "[ '$cut' != none ]"
        after_cut "$k"
      else
        cat "$out/rauc-$k" >"$out/deploy.log"
        wait $deployer
        rc=$?
        wait $target
        grep -v '^progress' "$out/deploy.log"
        check "after the cuts, a whole install succeeds and puts B first in GRUB's order" \
          "[ $rc -eq 0 ] && record_has '$out/disk.img' 'try B' && env_has ORDER='B A' && env_has B_OK=1"
      fi
    done
    "$arcsym" disk-status "$out/disk.img"
    ;;

  good_update)
    fresh_disk disk.img
    "$arcsym" deploy "$fix/v2.bundle" --disk "$out/disk.img" --progress none
    check "the deploy put B first in GRUB's order, bootable, no try spent" \
      "env_has ORDER='B A' && env_has B_OK=1 && env_has B_TRY=0 && env_has A_OK=1"
    "$arcsym" target-boot --disk "$out/disk.img" --boots 2 >"$out/boot.log" 2>&1
    rc=$?
    cat "$out/boot.log"
    check "GRUB boots B on its first try and B comes up healthy on 2.0.0" \
      "[ $rc -eq 0 ] && grep -q 'GRUB: booting slot B, try 1 of 3' '$out/boot.log' && grep -q 'health check: ok' '$out/boot.log' && grep -qx 'VERSION=2.0.0' '$out/boot.log'"
    check "one boot: GRUB chose once" "[ \$(grep -c 'GRUB: booting' '$out/boot.log') -eq 1 ]"
    check "the record: B good, booted B; GRUB's counter of B cleared" \
      "record_has '$out/disk.img' 'good B' && record_has '$out/disk.img' 'booted B' && env_has B_TRY=0 && env_has ORDER='B A'"
    ;;

  health_rollback)
    fresh_disk disk.img
    "$arcsym" deploy "$fix/v2-badcan.bundle" --disk "$out/disk.img" --progress none
    "$arcsym" target-boot --disk "$out/disk.img" --boots 3 >"$out/boot.log" 2>&1
    rc=$?
    cat "$out/boot.log"
    check "GRUB tries B, whose health check fails on can7" \
      "grep -q 'GRUB: booting slot B, try 1 of 3' '$out/boot.log' && grep -q 'health check: failed .*can7' '$out/boot.log'"
    # RAUC's mark-bad takes B off GRUB's list and leaves the order: GRUB passes over B.
    check "then GRUB boots A, healthy, on 1.0.0" \
      "[ $rc -eq 0 ] && grep -q 'GRUB: booting slot A, try 1 of 3 (ORDER=B A)' '$out/boot.log' && grep -qx 'VERSION=1.0.0' '$out/boot.log'"
    check "the record: B bad naming can7, A good; GRUB: B off its list" \
      "record_has '$out/disk.img' 'slot B state bad' && status_raw '$out/disk.img' | grep -q '^slot B reason health check failed: .*can7' && record_has '$out/disk.img' 'good A' && env_has B_OK=0 && env_has A_TRY=0"
    ;;

  corrupted_slot)
    fresh_disk disk.img
    "$arcsym" deploy "$fix/v2.bundle" --disk "$out/disk.img" --progress none
    # One bit of the manifest's signature in slot B (the second tar member: after the manifest's
    # header and padded data, and its own header). GRUB reads only kernel and rootfs.
    boff=$(status_raw "$out/disk.img" | sed -n 's/^slot B offset //p')
    msize=$(tar -xOf "$fix/v2.bundle" manifest | wc -c)
    at=$((boff + 512 + (msize + 511) / 512 * 512 + 512 + 7))
    byte=$(dd if="$out/disk.img" bs=1 skip="$at" count=1 status=none | od -An -tu1 | tr -d ' ')
    printf "\\$(printf %03o $((byte ^ 1)))" | dd of="$out/disk.img" bs=1 seek="$at" conv=notrunc status=none
    check "the bit is flipped on the disk" \
      "[ \"\$(dd if='$out/disk.img' bs=1 skip=$at count=1 status=none | od -An -tu1 | tr -d ' ')\" = $((byte ^ 1)) ]"
    "$arcsym" target-boot --disk "$out/disk.img" --boots 3 >"$out/boot.log" 2>&1
    rc=$?
    cat "$out/boot.log"
    check "GRUB boots B; B refuses itself: its signature does not verify" \
      "grep -q 'GRUB: booting slot B, try 1 of 3' '$out/boot.log' && grep -q 'health check: failed failed verification at boot: signature check failed' '$out/boot.log'"
    check "then GRUB boots A, healthy, on 1.0.0" \
      "[ $rc -eq 0 ] && grep -q 'GRUB: booting slot A' '$out/boot.log' && grep -qx 'VERSION=1.0.0' '$out/boot.log'"
    check "the record: B bad for its signature; GRUB: B off its list" \
      "record_has '$out/disk.img' 'slot B state bad' && status_raw '$out/disk.img' | grep -q '^slot B reason health check failed: failed verification at boot: signature check failed' && env_has B_OK=0"
    ;;

  boot_count)
    fresh_disk disk.img
    "$arcsym" deploy "$fix/v2-panic.bundle" --disk "$out/disk.img" --tries 2 --progress none
    "$arcsym" target-boot --disk "$out/disk.img" --boots 4 --boot-timeout 90 \
      --log "$out/console.log" >"$out/boot.log" 2>&1
    rc=$?
    cat "$out/boot.log"
    check "GRUB boots B twice (its init dies, the kernel panics and resets the machine)" \
      "grep -q 'GRUB: booting slot B, try 1 of 2' '$out/boot.log' && grep -q 'GRUB: booting slot B, try 2 of 2' '$out/boot.log' && grep -aq 'Attempted to kill init' '$out/console.log'"
    check "then GRUB gives B up and boots A, healthy" \
      "[ $rc -eq 0 ] && grep -q 'GRUB: slot B spent its 2 tries without a health verdict: given up' '$out/boot.log' && grep -qx 'VERSION=1.0.0' '$out/boot.log'"
    check "the record learnt it from GRUB: B bad after 2 boots without a verdict; A good" \
      "record_has '$out/disk.img' 'slot B state bad' && record_has '$out/disk.img' 'slot B reason boot attempts exhausted: 2 boot(s) without a health verdict' && record_has '$out/disk.img' 'good A'"
    ;;

  boot_hang)
    fresh_disk disk.img
    "$arcsym" deploy "$fix/v2-stuck.bundle" --disk "$out/disk.img" --tries 1 --progress none
    t0=$SECONDS
    "$arcsym" target-boot --disk "$out/disk.img" --boots 3 --boot-timeout 120 >"$out/boot.log" 2>&1
    rc=$?
    cat "$out/boot.log"
    echo "took $((SECONDS - t0)) s"
    check "GRUB boots B once, whose health check never ends" \
      "grep -q 'GRUB: booting slot B, try 1 of 1' '$out/boot.log' && grep -q 'booted slot B' '$out/boot.log' && [ \$(grep -c 'health check:' '$out/boot.log') -eq 1 ]"
    check "the watchdog resets it; GRUB gives B up and boots A, healthy" \
      "[ $rc -eq 0 ] && grep -q 'GRUB: slot B spent its 1 tries without a health verdict: given up' '$out/boot.log' && grep -q 'GRUB: booting slot A' '$out/boot.log' && grep -qx 'VERSION=1.0.0' '$out/boot.log'"
    check "the record: B bad, attempts exhausted; A good" \
      "record_has '$out/disk.img' 'slot B state bad' && record_has '$out/disk.img' 'good A'"
    ;;

  *) echo "unknown case $case"; exit 2 ;;
esac
finish
