#!/usr/bin/env bash
# Installs what Refinery needs, skipping whatever is already there (idempotent).
#   scripts/setup.sh run    the wasm toolchain (for building and serving the web app)
#   scripts/setup.sh test   that, plus Chromium, chromedriver, npm packages, rustfmt/clippy,
#                           and Python's numpy + shapely for the independent mesh checker,
#                           meshio, ezdxf, svgelements and gmsh for the formats tests' oracles
# Versions follow ../shared/TOOLCHAIN.md.
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-run}"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
say() { echo "setup: $*"; }

# The wasm-bindgen version pinned in Cargo.lock (wasm-bindgen-cli must match it exactly).
bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}

setup_run() {
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    say "adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
  if ! command -v wasm-pack >/dev/null || ! wasm-pack --version 2>/dev/null | grep -q "0.15.1"; then
    say "installing wasm-pack 0.15.1 (about 2 minutes)"
    cargo install --locked wasm-pack@0.15.1
  fi
  local v; v="$(bindgen_version)"
  if ! command -v wasm-bindgen >/dev/null || ! wasm-bindgen --version | grep -q "$v"; then
    say "installing wasm-bindgen-cli $v (about 3 minutes)"
    # Not --locked: its lockfile pins a crate version the registry index lacks.
    cargo install wasm-bindgen-cli@"$v"
  fi
}

setup_test() {
  setup_run
  for c in rustfmt clippy; do
    if ! rustup component list --installed | grep -q "^$c"; then
      say "adding rustup component $c"
      rustup component add "$c"
    fi
  done
  # The fuzz targets (fuzz/, run briefly by scripts/fuzz.sh) need nightly and cargo-fuzz.
  if ! rustup toolchain list | grep -q '^nightly'; then
    say "adding the nightly toolchain (for cargo-fuzz)"
    rustup toolchain install nightly --profile minimal
  fi
  if ! cargo fuzz --version >/dev/null 2>&1; then
    say "installing cargo-fuzz (about 1 minute)"
    cargo install cargo-fuzz --locked
  fi
  if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
    say "installing Debian's chromium and chromium-driver"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium chromium-driver
  fi
  if [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/typescript ] \
     || [ ! -d node_modules/triangle-wasm ]; then
    say "installing npm packages (playwright-core, no browser download; typescript and triangle-wasm for the npm package's tests and bench)"
    PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
  fi
  if ! python3 -c "import numpy, shapely" 2>/dev/null; then
    say "installing numpy and shapely for shared/tools/check_mesh.py"
    python3 -m pip install --quiet numpy shapely 2>/dev/null \
      || python3 -m pip install --quiet --break-system-packages numpy shapely 2>/dev/null \
      || { $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
           $SUDO apt-get install -y -qq python3-numpy python3-shapely; }
  fi
  # The importers' and exporters' oracles (tests/formats_oracle.py): other programs' readers
  # of SVG (svgelements), DXF (ezdxf) and .msh/.vtu (meshio), pinned.
  if ! python3 -c "import meshio, ezdxf, svgelements, gmsh" 2>/dev/null; then
    say "installing meshio, ezdxf, svgelements and gmsh (the formats tests' independent readers)"
    local pkgs="meshio==5.3.5 ezdxf==1.4.5 svgelements==1.9.6 gmsh==4.15.2"
    # shellcheck disable=SC2086
    python3 -m pip install --quiet $pkgs 2>/dev/null \
      || python3 -m pip install --quiet --break-system-packages $pkgs
  fi
  # The packages' tests and benches (tests/packages/, bench/packages.py): maturin builds the
  # wheel; the triangle package is the reference the wheel is compared with; pytest runs it.
  if ! python3 -c "import maturin, triangle, pytest" 2>/dev/null; then
    say "installing maturin, triangle and pytest (the Python wheel's build, reference and runner)"
    local pk="maturin==1.16.0 triangle==20250106 pytest==9.2.0"
    # shellcheck disable=SC2086
    python3 -m pip install --quiet $pk 2>/dev/null \
      || python3 -m pip install --quiet --break-system-packages $pk
  fi
}

case "$what" in
  run) setup_run ;;
  test) setup_test ;;
  *) echo "usage: $0 run|test" >&2; exit 2 ;;
esac
