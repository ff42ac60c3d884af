# Sourced by the LIGGGHTS scripts: sets LIGGGHTS to a runnable LIGGGHTS 3.8. An installed
# `liggghts` is used if there is one; otherwise Debian's packages `liggghts` and
# `libliggghts3` are downloaded and unpacked (not installed) into .cache/liggghts, because
# installing them pulls in ParaView, which removes libvtk9-dev. Their libraries (VTK 9,
# Open MPI) are the ones powderbench's own dependencies already bring.
find_liggghts() {
  if command -v liggghts >/dev/null; then LIGGGHTS=liggghts; return; fi
  local root=$PWD/.cache/liggghts
  if [ ! -x "$root/usr/bin/liggghts" ]; then
    mkdir -p "$root/debs"
    (cd "$root/debs" && apt-get download liggghts libliggghts3 2>/dev/null) ||
      { echo "liggghts_env.sh: cannot download Debian's liggghts packages (apt-get download liggghts libliggghts3)" >&2; exit 1; }
    for deb in "$root"/debs/*.deb; do dpkg -x "$deb" "$root"; done
  fi
  export LD_LIBRARY_PATH="$root/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  LIGGGHTS=$root/usr/bin/liggghts
  local banner
  banner=$("$LIGGGHTS" -log none -h 2>&1 || true)  # -h prints the help and exits 1
  [[ $banner == *LIGGGHTS* ]] || { echo "liggghts_env.sh: $LIGGGHTS does not run (missing libraries? ldd it)" >&2; exit 1; }
}
