# Sourced by the npm interop checks: need_npm_package PREFIX PACKAGE MARKER installs PACKAGE
# (name@version) under PREFIX unless PREFIX/node_modules/MARKER exists; exits 77 (ctest: skipped)
# when node or npm is missing or the install fails (offline), with one line saying why.
need_npm_package() {
  local prefix="$1" package="$2" marker="$3"
  if ! command -v node >/dev/null; then
    echo "SKIP: node is not installed (the comparison needs Node 18+)"; exit 77
  fi
  [ -e "$prefix/node_modules/$marker" ] && return 0
  if ! command -v npm >/dev/null; then
    echo "SKIP: npm is not installed, cannot install $package"; exit 77
  fi
  mkdir -p "$prefix"
  if ! timeout 300 npm install --prefix "$prefix" --no-audit --no-fund "$package" >"$prefix/npm.log" 2>&1; then
    echo "SKIP: 'npm install $package' failed (offline?); see $prefix/npm.log:"
    tail -3 "$prefix/npm.log"; exit 77
  fi
}
