#!/usr/bin/env bash
# The `phong` command line as a user meets it: exit codes, diagnostics on stderr, output files
# replaced only by complete images. Usage: cli_test.sh PHONG SOURCE_DIR CASE
set -u
phong=$1 src=$2 case=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

case $case in
  render_png)
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/a.png" --width 32 --height 24 || fail "exit $?"
    oiiotool --info "$work/a.png" | grep -q "32 x   24, 3 channel, uint8 png" || fail "not a 32×24 8-bit PNG"
    ;;
  render_png16_and_exr_layers)
    "$phong" render "$src/scenes/05-all-terms.json" -o "$work/a.png" --bits 16 --width 16 --height 12 || fail "png16"
    oiiotool --info "$work/a.png" | grep -q "uint16 png" || fail "not 16-bit"
    "$phong" render "$src/scenes/05-all-terms.json" -o "$work/a.exr" --layers --width 16 --height 12 || fail "exr"
    oiiotool --info -v "$work/a.exr" | grep -q "specular.B" || fail "no specular layer"
    ;;
  bad_scene_keeps_existing_output)
    echo precious > "$work/out.png"
    printf '{ "format": "phong-scene", "version": 1, "objects": [ { "type": "sphere", "radius": -1, "material": {} } ] }' > "$work/bad.json"
    "$phong" render "$work/bad.json" -o "$work/out.png" 2> "$work/err"
    code=$?
    [ $code -eq 1 ] || fail "exit $code, expected 1"
    grep -qF "$work/bad.json#/objects/0/radius: error: expected a number > 0, got -1" "$work/err" || fail "message: $(cat "$work/err")"
    [ "$(cat "$work/out.png")" = precious ] || fail "existing output was touched"
    [ "$(ls -A "$work" | wc -l)" -eq 3 ] || fail "stray files: $(ls -A "$work")"
    ;;
  syntax_error_has_line_and_column)
    printf '{\n  "format": "phong-scene",\n  "version": 1,,\n}\n' > "$work/s.json"
    "$phong" render "$work/s.json" -o "$work/o.png" 2> "$work/err" && fail "accepted a syntax error"
    grep -q "s.json:3:16: error: syntax error: unexpected" "$work/err" || fail "message: $(cat "$work/err")"
    ;;
  unwritable_output_is_an_error)
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/no/such/dir/o.png" --width 8 --height 8 2> "$work/err" && fail "exit 0"
    grep -q "error: cannot write" "$work/err" || fail "message: $(cat "$work/err")"
    ;;
  full_disk_keeps_existing_output)
    # A 64 KiB tmpfs holds the old image; the new one (256×256 float EXR, 768 KiB) cannot fit.
    mkdir "$work/disk"
    mount -t tmpfs -o size=64k tmpfs "$work/disk" 2>/dev/null || { echo "SKIP: cannot mount a tmpfs (needs root)"; exit 77; }
    trap 'umount "$work/disk"; rm -rf "$work"' EXIT
    echo precious > "$work/disk/out.exr"
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/disk/out.exr" --width 256 --height 256 2> "$work/err" && fail "exit 0 on a full disk"
    grep -q "out.exr: error: cannot write" "$work/err" || fail "message: $(cat "$work/err")"
    [ "$(cat "$work/disk/out.exr")" = precious ] || fail "existing output was touched"
    [ "$(ls -A "$work/disk" | wc -l)" -eq 1 ] || fail "stray files: $(ls -A "$work/disk")"
    ;;
  out_of_memory_is_a_clear_error)
    # 8192×8192 (the largest image allowed) with every layer needs 5 GiB of image buffers;
    # 2 GB of address space is enough to start phong (and load OpenImageIO) but not for those.
    echo precious > "$work/out.exr"
    (ulimit -v 2000000; "$phong" render "$src/scenes/01-ambient.json" -o "$work/out.exr" --size 8192x8192 --layers) 2> "$work/err"
    code=$?
    [ $code -eq 1 ] || fail "exit $code, expected 1: $(cat "$work/err")"
    grep -qF "01-ambient.json: error: out of memory compiling or rendering it at 8192x8192 with --layers" "$work/err" ||
      fail "message: $(cat "$work/err")"
    [ "$(cat "$work/out.exr")" = precious ] || fail "existing output was touched"
    [ "$(ls -A "$work" | wc -l)" -eq 2 ] || fail "stray files: $(ls -A "$work")"
    ;;
  size_override_beyond_the_pixel_limit_is_refused)
    # The scene's own size is checked by the loader; --size gets the same limit, before any
    # allocation, and the other sizes still render.
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/{width}x{height}.png" --size 16384x16384 --size 8x8 \
      2> "$work/err"
    code=$?
    [ $code -eq 1 ] || fail "exit $code, expected 1: $(cat "$work/err")"
    grep -qF "01-ambient.json: error: image of 16384×16384 pixels is too large (limit 67108864 pixels; its colour layer alone would need 3072 MiB)" "$work/err" ||
      fail "message: $(cat "$work/err")"
    [ -f "$work/8x8.png" ] || fail "the 8x8 image was not rendered"
    [ "$(ls -A "$work" | wc -l)" -eq 2 ] || fail "stray files: $(ls -A "$work")"
    ;;
  export_pov_writes_sdl_command_and_report)
    # Multi-pass (windowed lights): OUT.pov is a driver of the pass files; OUT.sh renders every
    # pass and writes the final image, run from any folder. Single pass: OUT.pov is the scene.
    mkdir "$work/my dir"
    "$phong" export-pov "$src/scenes/validation/04-attenuation.json" -o "$work/my dir/scene.pov" --width 16 --height 12 ||
      fail "exit $?"
    for f in scene.pov scene.ambient.pov scene.light0.pov scene.sh scene.export.md; do
      [ -f "$work/my dir/$f" ] || fail "no $f: $(ls "$work/my dir")"
    done
    grep -q '#include "scene.ambient.pov"' "$work/my dir/scene.pov" || fail "scene.pov is not the driver"
    "$phong" export-pov "$src/scenes/01-ambient.json" -o "$work/single.pov" || fail "single pass: exit $?"
    grep -q "^camera {" "$work/single.pov" || fail "single.pov is not the scene"
    if command -v povray > /dev/null && command -v oiiotool > /dev/null; then
      (cd / && "$work/my dir/scene.sh") > "$work/log" 2>&1 || fail "scene.sh: $(tail -5 "$work/log")"
      oiiotool --info "$work/my dir/scene.final.exr" | grep -q "16 x   12, 3 channel, float" ||
        fail "scene.final.exr: $(oiiotool --info "$work/my dir/scene.final.exr" 2>&1)"
      [ -f "$work/my dir/scene.final.png" ] || fail "no display image"
    elif [ "${CI:-}" = true ]; then
      fail "povray and oiiotool are needed to run the export's script (CI=true)"
    fi
    ;;
  batch_renders_every_scene_at_every_size)
    "$phong" render "$src/scenes/01-ambient.json" "$src/scenes/02-diffuse.json" -o "$work/{scene}-{width}x{height}.png" \
      --size 32x24 --size 20x10 --stats 2> "$work/err" || fail "exit $?: $(cat "$work/err")"
    for f in 01-ambient-32x24 01-ambient-20x10 02-diffuse-32x24 02-diffuse-20x10; do
      size=${f##*-}
      oiiotool --info "$work/$f.png" | grep -q "${size%x*} x *${size#*x}, 3 channel" || fail "$f.png: $(oiiotool --info "$work/$f.png" 2>&1)"
    done
    grep -q "phong: 4 images written, 0 failed" "$work/err" || fail "summary: $(cat "$work/err")"
    # The images equal single renders of the same scenes.
    "$phong" render "$src/scenes/02-diffuse.json" -o "$work/single.png" --width 20 --height 10 || fail "single render"
    idiff -fail 0 "$work/single.png" "$work/02-diffuse-20x10.png" > /dev/null || fail "batch image differs from a single render"
    ;;
  batch_output_pattern_errors)
    "$phong" render "$src/scenes/01-ambient.json" "$src/scenes/02-diffuse.json" -o "$work/x.png" 2> "$work/err" && fail "exit 0"
    grep -qF "error: 2 scenes would all be written to one file: put {scene} in the output name" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/{scene}.png" --size 8x8 --size 4x4 2> "$work/err" && fail "exit 0"
    grep -qF "error: 2 sizes would be written to one file: put {width} and {height}" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/{name}.png" 2> "$work/err" && fail "exit 0"
    grep -qF "error: unknown placeholder {name}: the placeholders are {scene}, {width}, {height} and {samples}" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/{scene}.png" --size 8by8 2> "$work/err" && fail "exit 0"
    grep -qF -- "--size 8by8: error: expected WIDTHxHEIGHT" "$work/err" || fail "message: $(cat "$work/err")"
    [ "$(ls -A "$work" | wc -l)" -eq 1 ] || fail "files written: $(ls -A "$work")"
    ;;
  batch_reports_bad_scene_and_renders_the_rest)
    printf '{ "format": "phong-scene", "version": 2 }' > "$work/bad.json"
    "$phong" render "$work/bad.json" "$src/scenes/01-ambient.json" -o "$work/{scene}.png" --size 8x6 --stats 2> "$work/err"
    [ $? -eq 1 ] || fail "exit code, expected 1"
    grep -qF "$work/bad.json#/version: error:" "$work/err" || fail "message: $(cat "$work/err")"
    grep -q "phong: 1 images written, 1 failed" "$work/err" || fail "summary: $(cat "$work/err")"
    [ -f "$work/01-ambient.png" ] && [ ! -e "$work/bad.png" ] || fail "files: $(ls -A "$work")"
    ;;
  batch_never_overwrites_its_own_image)
    mkdir "$work/d1" "$work/d2"
    cp "$src/scenes/01-ambient.json" "$work/d1/a.json"
    cp "$src/scenes/02-diffuse.json" "$work/d2/a.json"
    "$phong" render "$work/d1/a.json" "$work/d2/a.json" -o "$work/{scene}.png" --size 8x6 2> "$work/err" && fail "exit 0"
    grep -qF "$work/a.png: error: already written by this run from $work/d1/a.json" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$work/d1/a.json" -o "$work/first.png" --size 8x6 || fail "single render"
    idiff -fail 0 "$work/first.png" "$work/a.png" > /dev/null || fail "the first scene's image was replaced"
    ;;
  missing_image_library_is_a_clear_error)
    # The executable loads OpenImageIO from libphong-oiio.so beside it (image/image_library.h).
    cp "$phong" "$work/phong"
    echo precious > "$work/out.png"
    "$work/phong" render "$src/scenes/01-ambient.json" -o "$work/out.png" --width 8 --height 8 2> "$work/err" && fail "exit 0"
    grep -q "libphong-oiio.so: error: cannot load the image library" "$work/err" || fail "message: $(cat "$work/err")"
    [ "$(cat "$work/out.png")" = precious ] || fail "existing output was touched"
    "$work/phong" export-pov "$src/scenes/01-ambient.json" -o "$work/s.pov" || fail "export-pov needs no image library"
    ;;
  validate_exit_status_pass_fail_error)
    # 0 when every scene passed, 1 when one failed, 2 when one could not be validated; the last
    # line is always "N passed, N failed".
    scene="$src/scenes/validation/01-sphere-plane.json"
    "$phong" validate "$scene" --report "$work/r0" --width 32 --height 24 > "$work/out0" 2>&1
    code=$?
    [ $code -eq 0 ] || fail "a passing scene: exit $code: $(cat "$work/out0")"
    [ "$(tail -n 1 "$work/out0")" = "1 passed, 0 failed" ] || fail "last line: $(tail -n 1 "$work/out0")"
    # A POV-Ray that paints one sample of each beauty pass white: a real, unexplained difference.
    real=$(command -v povray)
    printf '#!/bin/sh\nset -e\nfor a in "$@"; do case "$a" in +O*) out="${a#+O}";; esac; done\n"%s" "$@"\ncase "$out" in *-id.png) ;; *) oiiotool "$out" --fill:color=1,1,1 1x1+3+2 -d uint16 -o "$out";; esac\n' "$real" > "$work/povray"
    chmod +x "$work/povray"
    PHONG_POVRAY="$work/povray" "$phong" validate "$scene" --report "$work/r1" --width 32 --height 24 > "$work/out1" 2>&1
    code=$?
    [ $code -eq 1 ] || fail "a failing scene: exit $code: $(cat "$work/out1")"
    grep -q "^FAIL 01-sphere-plane" "$work/out1" || fail "no FAIL line: $(cat "$work/out1")"
    grep -q "unexplained pixel (3, 2)" "$work/out1" || fail "the pixel is not named: $(cat "$work/out1")"
    grep -q "phong explain .*01-sphere-plane.json 3 2" "$work/out1" || fail "no command to inspect it: $(cat "$work/out1")"
    [ "$(tail -n 1 "$work/out1")" = "0 passed, 1 failed" ] || fail "last line: $(tail -n 1 "$work/out1")"
    # A scene that does not load, beside one that passes: ERROR with its cause, exit 2.
    printf '{ "format": ' > "$work/broken.json"
    "$phong" validate "$work/broken.json" "$scene" --report "$work/r2" --width 32 --height 24 > "$work/out2" 2>&1
    code=$?
    [ $code -eq 2 ] || fail "an unloadable scene: exit $code: $(cat "$work/out2")"
    grep -q "^ERROR broken: .*broken.json:1:13: error: syntax error" "$work/out2" || fail "no ERROR line: $(cat "$work/out2")"
    grep -q "FAIL broken" "$work/out2" && fail "an error reported as a failure"
    [ "$(tail -n 1 "$work/out2")" = "1 passed, 0 failed" ] || fail "last line: $(tail -n 1 "$work/out2")"
    # An unwritable report folder is an error, and no report is claimed.
    touch "$work/file"
    "$phong" validate "$scene" --report "$work/file/r" --width 32 --height 24 > "$work/out3" 2>&1
    code=$?
    [ $code -eq 2 ] || fail "an unwritable report: exit $code: $(cat "$work/out3")"
    grep -q "^report:" "$work/out3" && fail "claims a report it did not write: $(cat "$work/out3")"
    ;;
  validate_progress_on_a_terminal_only)
    # On a terminal (script(1) gives it one) a progress line counts scenes and POV-Ray passes;
    # piped, nothing but the results.
    scene="$src/scenes/validation/01-sphere-plane.json"
    script -qec "'$phong' validate '$scene' --report '$work/r' --width 16 --height 12" /dev/null > "$work/tty" 2>&1 ||
      fail "on a terminal: exit $?: $(cat "$work/tty")"
    grep -q "validate: 1/1 scenes, [0-9]*/[0-9]* POV-Ray passes" "$work/tty" || fail "no progress line: $(cat -v "$work/tty")"
    "$phong" validate "$scene" --report "$work/r" --width 16 --height 12 > "$work/pipe" 2>&1 || fail "piped: exit $?"
    grep -q "POV-Ray passes" "$work/pipe" && fail "progress when not on a terminal: $(cat "$work/pipe")"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "PASS $case"
