#!/usr/bin/env bash
# The win64 cross toolchain of the FMUs: a Debian root (debootstrap) with the packages of
# pins.txt, kept under <target>/tools/win64 and rebuilt when pins.txt or make-root.sh change.
#
#   toolchain.sh ensure          make the root unless it is current (prints its directory)
#   toolchain.sh cargo ARGS...   run Debian's cargo in the root for x86_64-pc-windows-gnu, in the
#                                current directory (inside the workspace), wine as the runner,
#                                the LUNAR_* variables passed on
#   toolchain.sh run CMD...      run any command in the root, in the current directory
#
# Environment: LUNAR_WIN64_TOOLS (default <workspace>/target/tools, or $CARGO_TARGET_DIR/tools)
# is where the root lives; LUNAR_WIN64_MIRROR overrides the Debian mirror, which is otherwise
# the host's own (from apt). Needs root (debootstrap, chroot, mount namespaces). The root is
# made by make-root.sh from pins.txt, and made anew when either of them changes.
#
# The root sees the workspace and the cargo target directory at their own paths (bind mounts in
# a private mount namespace, gone when the command ends) and the host's CA bundle, so that cargo
# reaches the registry as the host does. Every failure names its step.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
workspace="$(cd "$here/../../.." && pwd)"
target="${CARGO_TARGET_DIR:-$workspace/target}"
case "$target" in /*) ;; *) target="$PWD/$target" ;; esac
tools="${LUNAR_WIN64_TOOLS:-$target/tools}"
home="$tools/win64"
root="$home/root"
stamp_file="$home/stamp"
rust_target=x86_64-pc-windows-gnu

# What the root is made from: a change of either rebuilds the root.
stamp() { cat "$here/pins.txt" "$here/make-root.sh" | sha256sum | cut -d' ' -f1; }

# Runs "$@" in the root with the workspace, the target directory and the CA bundle mounted.
in_root() {
    local r="$root"
    local cwd="$PWD"
    local binds=("$workspace")
    case "$target/" in "$workspace"/*) ;; *) binds+=("$target") ;; esac
    local script='set -e; r="$1"; shift; n="$1"; shift
        for i in $(seq "$n"); do d="$1"; shift; mkdir -p "$r$d"; mount --bind "$d" "$r$d"; done
        cwd="$1"; shift
        mount --bind /etc/ssl/certs/ca-certificates.crt "$r/etc/ssl/certs/ca-certificates.crt"
        mount -t proc proc "$r/proc"
        mount --rbind /dev "$r/dev"
        mkdir -p -m 700 "$r/run/user/0"
        exec chroot "$r" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root TERM=dumb \
            XDG_RUNTIME_DIR=/run/user/0 WINEDEBUG=-all WINEPREFIX=/root/.wine sh -c "cd \"\$0\" && exec \"\$@\"" "$cwd" "$@"'
    unshare --mount --propagation private bash -c "$script" in_root "$r" "${#binds[@]}" "${binds[@]}" "$cwd" "$@"
}

ensure() {
    mkdir -p "$home"
    exec 9>"$home.lock"
    flock 9
    if [ ! -f "$stamp_file" ] || [ "$(cat "$stamp_file")" != "$(stamp)" ] || [ ! -x "$root/usr/bin/cargo" ]; then
        local start=$SECONDS
        rm -f "$stamp_file"
        bash "$here/make-root.sh" "$home" "$root" "$here/pins.txt"
        stamp >"$stamp_file"
        echo "win64 toolchain: made in $((SECONDS - start)) s" >&2
    fi
    flock -u 9
}

cmd="${1:-}"
shift || true
case "$cmd" in
ensure)
    ensure
    echo "$root"
    ;;
run)
    ensure
    in_root "$@"
    ;;
cargo)
    ensure
    # The project's own settings (LUNAR_*) reach the programs cargo runs, Wine's included.
    mapfile -t lunar < <(env | grep -E '^LUNAR_[A-Z0-9_]*=' || true)
    in_root env "${lunar[@]}" RUSTC_BOOTSTRAP=1 \
        CARGO_BUILD_TARGET="$rust_target" \
        CARGO_UNSTABLE_BUILD_STD=std,panic_unwind,test \
        CARGO_TARGET_DIR="$target/win64" \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER=/usr/lib/wine/wine64 \
        cargo "$@"
    ;;
*)
    echo "usage: toolchain.sh ensure | cargo ARGS... | run CMD..." >&2
    exit 2
    ;;
esac
