#!/usr/bin/env bash
# Makes the win64 toolchain's Debian root (toolchain.sh calls this when the root is missing or
# pins.txt or this script changed): debootstrap of the pinned suite from the host's Debian
# mirror, the pinned packages, the start and end objects of windows-gnu binaries, a Wine prefix.
#
#   make-root.sh HOME ROOT PINS    HOME: the folder of the logs; ROOT: the root to make
#
# Every failure names its step and the log to read.
set -euo pipefail
home="$1"
root="$2"
pins_file="$3"
rust_target=x86_64-pc-windows-gnu

fail() {
    echo "win64 toolchain: $1" >&2
    exit 1
}

# The pins without comments and blank lines.
pins() { grep -vE '^[[:space:]]*(#|$)' "$pins_file"; }
suite() { pins | awk '$1 == "suite" { print $2 }'; }
packages() { pins | grep -v '^suite '; }

# The host's main Debian archive (the one its own release comes from), as apt knows it.
mirror() {
    if [ -n "${LUNAR_WIN64_MIRROR:-}" ]; then
        echo "$LUNAR_WIN64_MIRROR"
        return
    fi
    command -v apt-get >/dev/null || fail "step 'find a Debian mirror': no apt-get on this host; set LUNAR_WIN64_MIRROR"
    local m
    archives() { apt-get indextargets --format '$(REPO_URI) $(RELEASE)' 2>/dev/null | awk '$2 !~ /-/ { print $1; exit }'; }
    m="$(archives)"
    if [ -z "$m" ]; then
        # A fresh machine may have no package lists yet: apt knows its sources only after this.
        apt-get update -qq >&2 || fail "step 'find a Debian mirror': apt-get update failed; set LUNAR_WIN64_MIRROR"
        m="$(archives)"
    fi
    [ -n "$m" ] || fail "step 'find a Debian mirror': apt lists no main Debian archive (apt-get indextargets); set LUNAR_WIN64_MIRROR"
    echo "${m%/}"
}

make_root() {
    [ "$(id -u)" = 0 ] || fail "step 'debootstrap': making the Debian root needs root (chroot, mounts)"
    for tool in debootstrap unshare chroot; do
        if ! command -v "$tool" >/dev/null; then
            if [ "$tool" = debootstrap ] && command -v apt-get >/dev/null; then
                echo "win64 toolchain: installing debootstrap on the host (apt-get)" >&2
                { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; } >&2 ||
                    fail "step 'install debootstrap': apt-get install debootstrap failed"
            else
                fail "step 'debootstrap': the host has no $tool"
            fi
        fi
    done
    [ -f /etc/ssl/certs/ca-certificates.crt ] || fail "step 'debootstrap': the host has no /etc/ssl/certs/ca-certificates.crt for cargo in the root"
    local m s tmp
    m="$(mirror)"
    s="$(suite)"
    [ -n "$s" ] || fail "step 'read pins': pins.txt names no suite"
    tmp="$home/root.tmp"
    rm -rf "$tmp" "$root"
    mkdir -p "$home"
    echo "win64 toolchain: debootstrap --variant=minbase $s $tmp ($m)" >&2
    debootstrap --variant=minbase "$s" "$tmp" "$m" >"$home/debootstrap.log" 2>&1 ||
        fail "step 'debootstrap $s from $m' failed; see $home/debootstrap.log"
    echo "deb $m $s main" >"$tmp/etc/apt/sources.list"
    cp /etc/resolv.conf "$tmp/etc/resolv.conf" 2>/dev/null || true
    mkdir -p "$tmp/etc/ssl/certs"
    touch "$tmp/etc/ssl/certs/ca-certificates.crt"
    local list
    mapfile -t list < <(packages)
    echo "win64 toolchain: apt-get install ${list[*]}" >&2
    {
        chroot "$tmp" apt-get update -q &&
            chroot "$tmp" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${list[@]}"
    } >"$home/apt.log" 2>&1 ||
        fail "step 'apt-get install ${list[*]}' in the $s root failed (a pinned version no longer on the mirror?); see $home/apt.log"
    # build-std compiles std but not the start and end objects that rustc links into every
    # windows-gnu binary; make them from the same sources, where rustc looks for them.
    local lib=/usr/lib/rustlib/$rust_target/lib src=/usr/lib/rustlib/src/rust/library/rtstartup
    chroot "$tmp" sh -c "mkdir -p $lib && for f in rsbegin rsend; do
        RUSTC_BOOTSTRAP=1 rustc --emit=obj --crate-type=lib --target $rust_target -C panic=abort -O \
            -o $lib/\$f.o $src/\$f.rs || exit 1; done" >"$home/rtstartup.log" 2>&1 ||
        fail "step 'compile rsbegin.o and rsend.o' failed; see $home/rtstartup.log"
    # Wine needs /proc and /dev: mounted in a mount namespace of its own, gone when it ends.
    unshare --mount --propagation private sh -c 'mount -t proc proc "$1/proc" && mount --rbind /dev "$1/dev" &&
        mkdir -p -m 700 "$1/run/user/0" && exec chroot "$1" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root \
            XDG_RUNTIME_DIR=/run/user/0 WINEDEBUG=-all WINEPREFIX=/root/.wine \
            /usr/lib/wine/wine64 wineboot --init' sh "$tmp" >"$home/wineboot.log" 2>&1 ||
        fail "step 'wineboot --init' failed; see $home/wineboot.log"
    mv "$tmp" "$root"
    echo "win64 toolchain: ready in $root" >&2
}


make_root
