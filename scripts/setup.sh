# Sourced by scripts/run and scripts/test: install missing Debian packages, then build.
set -euo pipefail
VSNET_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VSNET_BUILD="${VSNET_BUILD:-$VSNET_ROOT/build}"

VSNET_PACKAGES=(
  cmake g++ make pkg-config
  libbullet-dev libbullet-extras-dev libeigen3-dev liburdfdom-dev liboctomap-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev libompl-dev
  libalglib-dev libdynamicedt3d-dev libmujoco-dev
  libglfw3-dev libimgui-dev libgl-dev xvfb xauth libgl1-mesa-dri xdotool
  pybind11-dev python3-dev python3-numpy python3-matplotlib python3-yaml python3-pytest python3-scipy libstb-dev
  clang libclang-rt-14-dev
)

vsnet_install_deps() {
  local missing=()
  local pkg
  # one dpkg-query for all packages keeps the all-present case fast
  local installed
  installed="$(dpkg-query -W -f='${Package} ${Status}\n' "${VSNET_PACKAGES[@]}" 2>/dev/null || true)"
  for pkg in "${VSNET_PACKAGES[@]}"; do
    grep -q "^$pkg install ok installed" <<<"$installed" || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "vsnet: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

# vsnet_build [TARGET...]: configures once, then builds the targets (default:
# everything). Quiet when nothing changed: make's "Built target" lines are
# dropped, what is compiled or linked and every error still show.
vsnet_build() {
  if [ ! -f "$VSNET_BUILD/CMakeCache.txt" ]; then
    # a developer's ccache (not installed by us) makes rebuilds across clones cheap
    local launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    cmake -S "$VSNET_ROOT" -B "$VSNET_BUILD" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >&2
  fi
  local targets=()
  [ $# -gt 0 ] && targets=(--target "$@")
  cmake --build "$VSNET_BUILD" -j "$(nproc)" "${targets[@]}" 2>&1 |
    { grep -v -E '^\[ *[0-9]+%\] Built target |^Consolidate compiler generated dependencies' || true; } >&2
}
