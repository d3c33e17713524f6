#!/usr/bin/env bash
# The package holds what issue "Install and run it on a rig" lists, its conffiles are the configs, and its Depends
# were computed by dpkg-shlibdeps (the Debian library packages of Fast DDS, spdlog, fmt, libsystemd).
#   check_deb.sh DEB
set -u
. "$(dirname "$0")/../support/checks.sh"
deb=$1
files=$(dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|')
has() { grep -qxF -- "$1" <<<"$files"; }
for f in /usr/sbin/bikesimd /usr/bin/bikesimctl /usr/bin/bikesim /usr/bin/bikesim-rig \
         /etc/bikesim/rig.toml /etc/bikesim/virtual.toml /etc/bikesim/dds-local.xml /etc/bikesim/dds-lab.xml \
         /usr/lib/systemd/system/bikesimd.service /usr/lib/sysusers.d/bikesim.conf /usr/lib/tmpfiles.d/bikesim.conf \
         /usr/share/doc/bikesim/README.md /usr/share/doc/bikesim/docs/design.md /usr/share/doc/bikesim/copyright \
         /usr/share/doc/bikesim/changelog.gz /usr/share/doc/bikesim/examples/80-can0.network \
         /usr/share/man/man8/bikesimd.8.gz /usr/share/man/man1/bikesimctl.1.gz /usr/share/man/man1/bikesim.1.gz \
         /usr/share/man/man1/bikesim-rig.1.gz /usr/share/man/man5/bikesim.toml.5.gz \
         /usr/share/bash-completion/completions/bikesimctl /usr/share/bash-completion/completions/bikesim \
         /usr/share/bash-completion/completions/bikesim-rig; do
  check "contains $f" has "$f"
done
check "no static libraries or headers" bash -c '! grep -qE "\.a$|^/usr/include" <<<"$1"' _ "$files"
check "nothing under /usr/etc or /usr/local" bash -c '! grep -qE "^/usr/(etc|local)/" <<<"$1"' _ "$files"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dpkg-deb -e "$deb" "$tmp/DEBIAN"
check "conffiles = the shipped configs" test "$(sort "$tmp/DEBIAN/conffiles")" = \
  "$(printf '%s\n' /etc/bikesim/dds-lab.xml /etc/bikesim/dds-local.xml /etc/bikesim/rig.toml /etc/bikesim/virtual.toml)"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libfastrtps2.9 libfastcdr1 libfmt9 libtomlplusplus3 libc6 libgcc-s1; do
  check "Depends names $lib with a minimum version from its shlibs" grep -qE "(^|, )$lib \(>= " <<<"$depends"
done
for lib in libspdlog1.10 libsystemd0 libstdc++6; do
  check "Depends names $lib" grep -qF "$lib" <<<"$depends"
done
dpkg-deb -x "$deb" "$tmp/root"
unit=$tmp/root/usr/lib/systemd/system/bikesimd.service
check "the unit runs /usr/sbin/bikesimd with /etc/bikesim/rig.toml" grep -qx \
  "ExecStart=/usr/sbin/bikesimd --config /etc/bikesim/rig.toml" "$unit"
check "the unit's Documentation= names installed files" grep -q "file:///usr/share/doc/bikesim/README.md" "$unit"
check "the package's filename is bikesim_<version>_amd64.deb" \
  test "$(basename "$deb")" = "bikesim_$(dpkg-deb -f "$deb" Version)_amd64.deb"
((failures == 0))
