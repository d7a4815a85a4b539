# Sourced by the setup scripts: zoo_install_missing PACKAGE... installs, with apt-get and without
# recommends, those of Debian's packages that are not installed yet (as root, or through sudo),
# and sets sudo_cmd for the caller's own commands that need root.
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
zoo_install_missing() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "zoovolume: installing ${missing[*]}"
    "${sudo_cmd[@]}" apt-get update -q
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends \
      "${missing[@]}"
  fi
}
