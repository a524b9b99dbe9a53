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
  export_pov_writes_sdl_command_and_report)
    "$phong" export-pov "$src/scenes/validation/04-attenuation.json" -o "$work/scene.pov" || fail "exit $?"
    ls "$work" | grep -q "scene.ambient.pov" || fail "no ambient pass: $(ls "$work")"
    [ -f "$work/scene.sh" ] && [ -f "$work/scene.export.md" ] || fail "no command script or report: $(ls "$work")"
    grep -q "povray" "$work/scene.sh" || fail "no povray command"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "PASS $case"
