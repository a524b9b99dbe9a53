#!/usr/bin/env bash
# phong as installed: `cmake --install` into a prefix that is then moved, and the .deb CPack
# makes. Usage: install_test.sh BUILD SOURCE_DIR CASE CMAKE CPACK PHONG
set -u
build=$1 src=$2 case=$3 cmake=$4 cpack=$5 phong=$6
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# The installed tree at PREFIX (a real one or a .deb unpacked) holds every file, its
# executable renders a bundled example to PNG and EXR (the build tree's bytes) with the module
# from PREFIX/lib/phong, also when started through a symbolic link, and the man page and bash
# completion describe the commands.
check_prefix() {  # PREFIX
  local p=$1
  for f in bin/phong lib/phong/libphong-oiio.so share/phong/phong-scene.schema.json share/doc/phong/README.md \
           share/doc/phong/docs/model.md share/doc/phong/scenes/README.md share/doc/phong/examples/showcase.json \
           share/doc/phong/examples/models/torus.obj share/bash-completion/completions/phong; do
    [ -f "$p/$f" ] || fail "no $f in $p: $(cd "$p" && find . -type f | sort | head -40)"
  done
  [ -e "$p/bin/libphong-oiio.so" ] && fail "the module is beside the executable: the test would not test the lookup"
  if command -v help2man > /dev/null || [ "${CI:-}" = true ]; then
    [ -f "$p/share/man/man1/phong.1" ] || fail "no man page (help2man is installed)"
    for s in '^\.SH SYNOPSIS' '^\.SH COMMANDS' '^\.SS render' '^\.SS compare' '^\.SH "EXIT STATUS"' 'compression'; do
      grep -q -- "$s" "$p/share/man/man1/phong.1" || fail "man page lacks $s"
    done
  fi
  local scene=$p/share/doc/phong/examples/showcase.json
  "$phong" render "$scene" -o "$work/build.png" --size 64x40 || fail "build tree render"
  "$phong" render "$scene" -o "$work/build.exr" --size 64x40 --layers || fail "build tree EXR"
  "$p/bin/phong" render "$scene" -o "$work/installed.png" --size 64x40 2> "$work/err" || fail "installed PNG: $(cat "$work/err")"
  "$p/bin/phong" render "$scene" -o "$work/installed.exr" --size 64x40 --layers 2> "$work/err" || fail "installed EXR: $(cat "$work/err")"
  cmp "$work/build.png" "$work/installed.png" || fail "PNG differs from the build tree's"
  cmp "$work/build.exr" "$work/installed.exr" || fail "EXR differs from the build tree's"
  "$p/bin/phong" --version | grep -qF "(loaded from $p/lib/phong/libphong-oiio.so" || fail "--version: $("$p/bin/phong" --version)"
  mkdir -p "$work/links"
  ln -sf "$p/bin/phong" "$work/links/phong"
  "$work/links/phong" render "$scene" -o "$work/link.png" --size 64x40 || fail "through a symbolic link"
  # The Python package, where the build has one (PHONG_PYTHON), imports from the prefix alone and
  # renders the same pixels as the installed executable's EXR (not the build tree's module).
  if [ -d "$build/python/phong" ]; then
    local pkg=$p/lib/python3/dist-packages
    [ -f "$pkg/phong/__init__.py" ] || fail "the prefix lacks the Python package ($pkg/phong)"
    (cd "$work" && PYTHONPATH=$pkg /usr/bin/python3 -c "
import numpy, phong, sys
assert phong.__file__.startswith('$pkg'), phong.__file__
image = phong.render(phong.load('$scene'), width=64, height=40)['color']
exr = phong.read('$work/installed.exr')
assert exr['channels'][:3] == ['R', 'G', 'B'], exr['channels']
assert numpy.array_equal(image, exr['pixels'][..., :3]), 'installed module and installed executable differ'
") 2> "$work/err" || fail "the installed Python package: $(cat "$work/err")"
  fi
  cmp "$work/build.png" "$work/link.png" || fail "PNG through a link differs"
  rm -f "$work"/build.* "$work"/installed.* "$work/link.png"
  # Completion: commands, a command's options, an option's values.
  complete_words() {  # WORD... (the last is completed)
    bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _phong; echo "${COMPREPLY[*]}"' _ \
      "$p/share/bash-completion/completions/phong" "$@"
  }
  [ "$(complete_words phong re)" = render ] || fail "completion of 're': '$(complete_words phong re)'"
  [ "$(complete_words phong ex)" = "export-pov explain" ] || fail "completion of 'ex': '$(complete_words phong ex)'"
  [ "$(complete_words phong render s.json --comp)" = --compression ] || fail "--comp: '$(complete_words phong render s.json --comp)'"
  [ "$(complete_words phong render s.json --bits '')" = "8 16 32" ] || fail "--bits: '$(complete_words phong render s.json --bits '')'"
  [ "$(complete_words phong compare s.json i.png --encoding l)" = linear ] || fail "--encoding: '$(complete_words phong compare s.json i.png --encoding l)'"
  [ "$(complete_words phong render s.json --compression pi)" = piz ] || fail "--compression values"
  complete_words phong validate --r | grep -qw -- --report || fail "validate's --report"
}

case $case in
  relocated_prefix_renders)
    "$cmake" --install "$build" --prefix "$work/first" > "$work/log" 2>&1 || fail "cmake --install: $(tail -5 "$work/log")"
    mkdir "$work/elsewhere"
    mv "$work/first" "$work/elsewhere/moved"
    check_prefix "$work/elsewhere/moved"
    ;;
  deb_package_contents)
    command -v dpkg-deb > /dev/null || { echo "SKIP: dpkg-deb is needed"; exit 77; }
    (cd "$build" && "$cpack" -G DEB -B "$work/pkg") > "$work/log" 2>&1 || fail "cpack: $(tail -20 "$work/log")"
    deb=$(ls "$work"/pkg/phong_*.deb 2> /dev/null | head -n 1)
    [ -n "$deb" ] || fail "no .deb: $(ls "$work/pkg")"
    dpkg-deb -c "$deb" > "$work/list" || fail "dpkg-deb -c"
    for f in ./usr/bin/phong ./usr/lib/phong/libphong-oiio.so ./usr/share/phong/phong-scene.schema.json \
             ./usr/share/man/man1/phong.1 ./usr/share/bash-completion/completions/phong ./usr/share/doc/phong/README.md; do
      grep -q " $f$" "$work/list" || fail "the .deb lacks $f: $(cat "$work/list")"
    done
    depends=$(dpkg-deb -f "$deb" Depends)
    names=$(echo "$depends" | tr ',|' '\n\n' | sed 's/^ *//; s/[ (].*//' | sort -u)
    for d in libopenimageio2.4 libc6 libstdc++6; do
      grep -qx "$d" <<< "$names" || fail "Depends lacks $d: $depends"
    done
    # Every package Depends names is installed here (dpkg-shlibdeps took them from these libraries).
    for d in $names; do
      dpkg -s "$d" > /dev/null 2>&1 || fail "Depends names $d, which is not an installed package"
    done
    [ "$(dpkg-deb -f "$deb" Version)" = "$(sed -n 's/^project(phong VERSION \([0-9.]*\) .*/\1/p' "$src/CMakeLists.txt")" ] ||
      fail "Version: $(dpkg-deb -f "$deb" Version)"
    # Unpacked anywhere, its /usr is a prefix like any other.
    dpkg-deb -x "$deb" "$work/root" || fail "dpkg-deb -x"
    check_prefix "$work/root/usr"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "PASS $case"
