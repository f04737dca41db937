# The peers' two prerequisites, sourced (not run) by bench/compare.sh and scripts/quality.sh so
# that both measure the same CGAL build and the same Python packages. Each function takes the
# calling script's name first, for its messages.

# peers_venv TAG VENV: makes sure VENV has open3d and pymeshlab. When it lacks them it is created
# with meshq's packages as well, so the same venv can serve as MESHQ_VENV.
peers_venv() {
  local tag=$1 venv=$2
  "$venv/bin/python" -c 'import open3d, pymeshlab' 2>/dev/null && return 0
  echo "$tag: creating the peers' venv in $venv (open3d, pymeshlab)" >&2
  python3 -m venv "$venv" || return 1
  "$venv/bin/pip" install -q open3d pymeshlab numpy scipy plyfile trimesh
}

# cgal_afsr_bin TAG ROOT TARGET: prints the path of a built bench/cgal_afsr.cpp: $CGAL_AFSR when
# set, otherwise TARGET/cgal/cgal_afsr, compiled again whenever the source is newer.
cgal_afsr_bin() {
  local tag=$1 root=$2 target=$3
  if [[ -n ${CGAL_AFSR:-} ]]; then echo "$CGAL_AFSR"; return 0; fi
  local bin=$target/cgal/cgal_afsr
  if [[ ! -x $bin || $root/bench/cgal_afsr.cpp -nt $bin ]]; then
    local ver; ver=$(dpkg-query -W -f '${Version}' libcgal-dev 2>/dev/null || echo '?')
    echo "$tag: compiling bench/cgal_afsr.cpp (CGAL $ver)" >&2
    mkdir -p "$(dirname "$bin")" || return 1
    # stdout is the path the caller captures; the compiler's chatter goes to stderr
    g++ -O2 -DNDEBUG -std=c++17 "$root/bench/cgal_afsr.cpp" -o "$bin" -lgmp -lmpfr >&2 || return 1
  fi
  echo "$bin"
}
