#!/usr/bin/env bash
# Warnings for likely mistakes on the command line (lint/scene_warnings.h): one line each on
# stderr, exit status unchanged, --no-warnings silences them. Usage: warnings_test.sh PHONG SOURCE_DIR CASE
set -u
phong=$1 src=$2 case=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A sound scene with its fov in radians by mistake.
sed 's/"fov": 40/"fov": 0.7/' "$src/scenes/05-all-terms.json" > "$work/tiny-fov.json"
grep -q '"fov": 0.7' "$work/tiny-fov.json" || fail "the test scene was not made"

case $case in
  render_warns_and_still_succeeds)
    "$phong" render "$work/tiny-fov.json" --size 16x12 --size 32x24 -o "$work/a-{width}x{height}.png" \
      2> "$work/err" || fail "exit $?"
    [ -s "$work/a-16x12.png" ] && [ -s "$work/a-32x24.png" ] || fail "no images"
    grep -qxF "$work/tiny-fov.json#/camera/fov: warning: a field of view of 0.7°: fov is in degrees (0.7 radians would be \"fov\": 40.1)" "$work/err" ||
      fail "message: $(cat "$work/err")"
    [ "$(wc -l < "$work/err")" -eq 1 ] || fail "not one line for two sizes: $(cat "$work/err")"
    ;;
  no_warnings_silences_them)
    "$phong" render "$work/tiny-fov.json" -o "$work/a.png" --width 16 --height 12 --no-warnings 2> "$work/err" || fail "exit $?"
    [ ! -s "$work/err" ] || fail "printed: $(cat "$work/err")"
    # A sound scene prints nothing either.
    "$phong" render "$src/scenes/05-all-terms.json" -o "$work/b.png" --width 16 --height 12 2> "$work/err" || fail "exit $?"
    [ ! -s "$work/err" ] || fail "printed: $(cat "$work/err")"
    ;;
  compare_and_validate_warn)
    "$phong" render "$work/tiny-fov.json" -o "$work/a.png" --no-warnings || fail "render"
    "$phong" compare "$work/tiny-fov.json" "$work/a.png" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 0 ] || fail "compare exit $code: $(cat "$work/out" "$work/err")"
    grep -q "tiny-fov.json#/camera/fov: warning:" "$work/err" || fail "compare: $(cat "$work/err")"
    "$phong" compare "$work/tiny-fov.json" "$work/a.png" --no-warnings > /dev/null 2> "$work/err" || fail "compare"
    [ ! -s "$work/err" ] || fail "compare --no-warnings printed: $(cat "$work/err")"
    # validate warns before it starts (a scene that does not load just fails as before).
    PATH=/nonexistent "$phong" validate "$work/tiny-fov.json" --report "$work/r" > "$work/out" 2> "$work/err"
    grep -q "tiny-fov.json#/camera/fov: warning:" "$work/err" || fail "validate: $(cat "$work/err")"
    PATH=/nonexistent "$phong" validate "$work/tiny-fov.json" --report "$work/r" --no-warnings > "$work/out" 2> "$work/err"
    ! grep -q "warning:" "$work/err" || fail "validate --no-warnings printed: $(cat "$work/err")"
    ;;
  *) fail "unknown case $case" ;;
esac
echo PASS
