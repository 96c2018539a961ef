#!/usr/bin/env bash
# Unpacks the headers of Ipopt's sources, of the installed coinor-libipopt-dev's version, into
# ${1:-/usr/local/src/mcmotion/coinor-ipopt-<upstream version>}/Ipopt/src, for the condensed KKT solver
# (include/mcmotion/nlp/ipopt_condensed_solver.hpp; Debian does not install Ipopt's internal headers).
# They come from Debian's own source package (apt-get source), through a private deb-src list built from
# this machine's Debian mirror, so the system's apt lists are not touched. Run as root or with sudo.
# Nothing is copied into the repository. Does nothing when the headers are already there.
set -euo pipefail
src_version="$(dpkg-query -W -f='${source:Version}' coinor-libipopt-dev)"  # e.g. 3.11.9-2.3
upstream="${src_version%-*}"
dest="${1:-/usr/local/src/mcmotion/coinor-ipopt-$upstream}"
[ -f "$dest/Ipopt/src/Algorithm/IpAugSystemSolver.hpp" ] && exit 0
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
# The machine's Debian mirror (deb822 or one-line sources), else Debian's own.
uri=""
if [ -f /etc/apt/sources.list.d/debian.sources ]; then
  uri="$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)"
fi
if [ -z "$uri" ] && [ -f /etc/apt/sources.list ]; then
  uri="$(awk '$1 == "deb" && $0 !~ /security/ {for (i = 2; i <= NF; ++i) if ($i ~ /^https?:/) {print $i; exit}}' /etc/apt/sources.list)"
fi
uri="${uri:-http://deb.debian.org/debian}"
suite="$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/parts" "$tmp/lists/partial" "$tmp/cache/archives/partial" "$tmp/get"
printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
  "$uri" "$suite" > "$tmp/parts/mcmotion-src.sources"
apt_opts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$tmp/parts" -o "Dir::State::Lists=$tmp/lists"
          -o "Dir::Cache=$tmp/cache" -o "APT::Sandbox::User=$(id -un)" -qq)
apt-get "${apt_opts[@]}" update
(cd "$tmp/get" && apt-get "${apt_opts[@]}" source --download-only "coinor-ipopt=$src_version")
orig="$(ls "$tmp/get"/coinor-ipopt_"$upstream".orig.tar.*)"
tar xf "$orig" -C "$tmp" --wildcards '*/Ipopt/src/*'
top="$(ls -d "$tmp"/Ipopt-*/Ipopt)"
# Only the headers, under a temporary name first: a half-unpacked folder is never left at $dest.
stage="$tmp/stage/Ipopt"
mkdir -p "$stage"
(cd "$top" && find src \( -name '*.hpp' -o -name '*.h' \) -print0 | xargs -0 cp --parents -t "$stage")
$sudo mkdir -p "$(dirname "$dest")"
$sudo rm -rf "$dest.partial"
$sudo cp -r "$tmp/stage" "$dest.partial"
$sudo mv "$dest.partial" "$dest"
echo "Ipopt $upstream headers in $dest"
