#!/usr/bin/env bash
# The release check: build the sdist and the wheel (the wheel from the sdist) from a clean copy of
# the checkout, check what they contain, install the wheel into a FRESH virtual environment (its
# dependencies from the package index; pip's cache makes a rerun quick) and run the command line
# from a folder outside the checkout, with empty result and numba caches, checking its output.
#
#   bash scripts/wheel_check.sh          (or: make wheel-check)
#   PYTHON=python3.12 bash scripts/wheel_check.sh    another interpreter
#   KEEP=1 bash scripts/wheel_check.sh   keep the temporary folder (its path is printed)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON="${PYTHON:-python3}"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/trackstab-wheel-check.XXXXXX")"
if [ -z "${KEEP:-}" ]; then trap 'rm -rf "$WORK"' EXIT; fi
SECONDS=0
step() { printf '[wheel-check %4ss] %s\n' "$SECONDS" "$*"; }
fail() { printf 'wheel-check: FAILED: %s\n' "$*" >&2; exit 1; }
# run "$@" quietly; print its output if it fails
quiet() { local log="$WORK/last.log"; "$@" >"$log" 2>&1 || { cat "$log" >&2; fail "$*"; }; }

VERSION="$(sed -n 's/^__version__ = "\(.*\)"$/\1/p' "$ROOT/trackstab_exact/version.py")"
[ -n "$VERSION" ] || fail "no __version__ = \"...\" line in trackstab_exact/version.py"
step "trackstab_exact $VERSION, $("$PYTHON" -V 2>&1), in $WORK"

# 1. a clean copy: the files git tracks or would add (no .venv, caches, egg-info or build/)
mkdir -p "$WORK/src"
if git -C "$ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    (cd "$ROOT" && git ls-files -z --cached --others --exclude-standard \
        | "$PYTHON" -c 'import os, sys; sys.stdout.write("".join(f + "\0" for f in sys.stdin.read().split("\0") if f and os.path.isfile(f)))' \
        | tar --null -T - -cf -) | tar -C "$WORK/src" -xf -
else
    tar -C "$ROOT" --exclude=.venv --exclude=.git --exclude='*.egg-info' --exclude=build --exclude=dist \
        -cf - . | tar -C "$WORK/src" -xf -
fi

# 2. build tools in their own environment, then the sdist and the wheel
step "build tools (build>=1.2,<2) in a scratch environment"
quiet "$PYTHON" -m venv "$WORK/buildenv"
quiet "$WORK/buildenv/bin/python" -m pip install --disable-pip-version-check "build>=1.2,<2"
step "python -m build: the sdist, then the wheel from the sdist"
quiet "$WORK/buildenv/bin/python" -m build --outdir "$WORK/dist" "$WORK/src"
SDIST="$(ls "$WORK"/dist/trackstab_exact-"$VERSION".tar.gz)"
WHEEL="$(ls "$WORK"/dist/trackstab_exact-"$VERSION"-py3-none-any.whl)"
step "built $(basename "$SDIST") and $(basename "$WHEEL")"

# 3. their contents: every module of the package (the generated code included) in both, the
# release files in the sdist, the license and the metadata in the wheel
"$PYTHON" - "$WORK/src" "$SDIST" "$WHEEL" "$VERSION" <<'EOF'
import pathlib, sys, tarfile, zipfile
src, sdist, wheel, version = sys.argv[1:]
modules = {str(p.relative_to(src)) for p in pathlib.Path(src, "trackstab_exact").rglob("*.py")}
top = f"trackstab_exact-{version}/"
in_sdist = {n[len(top):] for n in tarfile.open(sdist).getnames() if n.startswith(top)}
in_wheel = set(zipfile.ZipFile(wheel).namelist())
dist_info = f"trackstab_exact-{version}.dist-info/"
problems = [f"sdist lacks {f}" for f in sorted(modules | {"LICENSE", "CITATION.cff", "CHANGELOG.md",
                                                          "README.md", "pyproject.toml", "MANIFEST.in"})
            if f not in in_sdist]
problems += [f"wheel lacks {f}" for f in sorted(modules | {dist_info + "licenses/LICENSE"}) if f not in in_wheel]
problems += [f"sdist has {f}" for f in in_sdist if f.endswith((".pyc", ".so")) or "__pycache__" in f]
meta = zipfile.ZipFile(wheel).read(dist_info + "METADATA").decode()
for field in (f"Version: {version}", "License-Expression: MIT", "Requires-Dist: numba",
              "Requires-Dist: python-flint"):
    if field not in meta:
        problems.append(f"wheel METADATA lacks {field!r}")
entry = zipfile.ZipFile(wheel).read(dist_info + "entry_points.txt").decode()
if "trackstab = trackstab_exact.cli:main" not in entry:
    problems.append("wheel has no trackstab console script")
if problems:
    sys.exit("wheel-check: FAILED:\n  " + "\n  ".join(problems))
print(f"  contents: {len(modules)} modules in both, release files in the sdist, LICENSE and "
      f"metadata in the wheel")
EOF

# 4. a fresh environment with the wheel and its dependencies
step "fresh virtual environment; pip install the wheel (dependencies from the index)"
quiet "$PYTHON" -m venv "$WORK/venv"
quiet "$WORK/venv/bin/python" -m pip install --disable-pip-version-check "$WHEEL"

# 5. the command line, from a folder outside the checkout, with empty caches
mkdir -p "$WORK/run"
cd "$WORK/run"
export TRACKSTAB_NUMBA_CACHE="$WORK/numba" TRACKSTAB_CACHE="$WORK/run/.trackstab_cache" MPLBACKEND=Agg
unset PYTHONPATH TRACKSTAB_NO_JIT TRACKSTAB_NO_AOT
TS="$WORK/venv/bin/trackstab"
where="$("$WORK/venv/bin/python" -c 'import trackstab_exact; print(trackstab_exact.__file__)')"
case "$where" in "$WORK/venv/"*) ;; *) fail "trackstab_exact imported from $where, not the fresh environment";; esac

# expect NAME FILE PATTERN...: each extended regular expression must match a line of FILE
expect() {
    local name="$1" file="$2"; shift 2
    for pat in "$@"; do
        grep -Eq -- "$pat" "$file" || { cat "$file" >&2; fail "$name: no line matches '$pat'"; }
    done
}
run() {  # run NAME ARGS...: output in $WORK/NAME.out, warnings in $WORK/NAME.err (shown)
    local name="$1"; shift
    local t0=$SECONDS
    "$TS" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" || { cat "$WORK/$name.out" "$WORK/$name.err" >&2; fail "trackstab $*"; }
    [ -s "$WORK/$name.err" ] && sed 's/^/  stderr: /' "$WORK/$name.err"
    step "trackstab $* ($((SECONDS - t0)) s)"
}

run version --version
[ "$(cat "$WORK/version.out")" = "trackstab_exact $VERSION" ] || fail "--version printed '$(cat "$WORK/version.out")'"

run resonances critical-velocities --preset case3
expect critical-velocities "$WORK/resonances.out" \
    '^1 +CV2 +CV +2 +0\.444855240351453141757757976721 ' \
    '^2 +FCV +FCV +2 +0\.745474546362406664863807954046 ' \
    '^3 +CV3 +CV +3 +0\.750039878975852290979438065443 '

# the first run compiles the kernels (and builds the ahead-of-time modules where a C compiler
# is found); the second loads what the first left
for pass in 1 2; do
    run "mass_cv_$pass" mass-critical-velocity --preset case3 --damping 0.01 --eta-M 60
    expect mass-critical-velocity "$WORK/mass_cv_$pass.out" \
        '^60 +0\.463695130398449 .* 2 +15 +True$' '^alpha_cr = 0\.463695130398449$'
done
cmp -s "$WORK/mass_cv_1.out" "$WORK/mass_cv_2.out" || fail "the two mass-critical-velocity runs differ"
# with a C compiler at hand the three ahead-of-time modules must have been built (numba.pycc
# needs setuptools too: a dependency of the package)
aot="$(find "$WORK/numba" -name '_*_aot*' ! -name '*.failed' | wc -l)"
if command -v "${CC:-cc}" >/dev/null 2>&1 && [ "$aot" -ne 3 ]; then
    find "$WORK/numba" -name '*.failed' -exec cat {} + >&2
    fail "a C compiler (${CC:-cc}) is here, but $aot of the 3 ahead-of-time modules were built"
fi
step "passed ($aot ahead-of-time module(s) built; total $SECONDS s)"
