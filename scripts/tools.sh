# Sourced by the scripts: install each tool the build and the tests need when it is
# missing or at the wrong version, and skip it otherwise. Nothing here downloads a
# prebuilt binary from a code host: the CLIs build from source with cargo, the browser
# and its driver are Debian's, binaryen comes from npm.

WASM_BINDGEN_VERSION=0.2.130 # must equal the wasm-bindgen crate in Cargo.lock
WASM_PACK_VERSION=0.15.1
BINARYEN_VERSION=132.0.0     # Debian's binaryen (108) emits modules that fail to load
WASM_OPT=target/tools/node_modules/.bin/wasm-opt

ensure_targets() {
  for target in wasm32-unknown-unknown wasm32-wasip1; do
    rustup target list --installed | grep -qx "$target" || rustup target add "$target"
  done
}

ensure_wasm_bindgen() {
  if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$WASM_BINDGEN_VERSION" ]; then
    # Not --locked: the CLI's own lockfile pins a release the registry no longer serves.
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
  fi
}

# wasm-pack drives the wasm build and the browser tests; it uses the wasm-bindgen on
# PATH when its version matches Cargo.lock (ensure_wasm_bindgen first), so it never
# downloads one.
ensure_wasm_pack() {
  ensure_wasm_bindgen
  if [ "$(wasm-pack --version 2>/dev/null | awk '{print $2}')" != "$WASM_PACK_VERSION" ]; then
    cargo install wasm-pack --version "$WASM_PACK_VERSION" --locked
  fi
}

ensure_node() {
  command -v node >/dev/null && command -v npm >/dev/null && return
  apt-get update && apt-get install -y nodejs npm
}

ensure_wasm_opt() {
  ensure_node
  if [ "$("$WASM_OPT" --version 2>/dev/null | awk '{print $3}')" != "${BINARYEN_VERSION%%.*}" ]; then
    mkdir -p target/tools
    npm install --prefix target/tools --no-audit --no-fund --no-save "binaryen@$BINARYEN_VERSION"
  fi
}

# Debian's Chromium and ChromeDriver for the browser tests (never a downloaded browser).
ensure_chromium() {
  if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
    apt-get update && apt-get install -y chromium chromium-driver
  fi
}
