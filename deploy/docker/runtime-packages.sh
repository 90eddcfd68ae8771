#!/usr/bin/env bash
# Checks that deploy/docker/runtime-packages.txt names every Debian package the installed binaries
# need at run time: every shared library ldd finds, mapped back to the package that ships it. The
# image build fails here rather than a container failing to start.
#   runtime-packages.sh LIST BINARY...
set -euo pipefail
list=$1; shift
needed=$(
  for binary in "$@"; do
    ldd "$binary" | awk '$2 == "=>" && $3 ~ /^\// {print $3}'
  done | sort -u | while read -r lib; do
    # Debian 12 is usr-merged: dpkg may know the file under /lib, /usr/lib or only its real path.
    for candidate in "$lib" "/usr$lib" "$(realpath "$lib")"; do
      if owner=$(dpkg-query -S "$candidate" 2>/dev/null); then
        echo "${owner%%:*}"
        continue 2
      fi
    done
    echo "runtime-packages: no package ships $lib" >&2
    exit 1
  done | sort -u
)
missing=$(comm -23 <(echo "$needed") <(grep -v '^#' "$list" | sort -u))
if [[ -n $missing ]]; then
  echo "runtime-packages: add to $list:" $missing >&2
  exit 1
fi
echo "runtime-packages: $list covers $(echo "$needed" | wc -l) packages"
