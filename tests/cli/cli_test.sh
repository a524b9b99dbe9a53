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
  interrupted_write_leaves_no_partial_file)
    # SIGTERM and SIGINT while an image is being written (a 4000×3000 EXR, zip: a second or
    # more): the process ends as the signal ends it (143, 130), its hidden temporary is gone and
    # the file it was replacing is as it was. (`env --default-signal`: a background job of a
    # script starts with SIGINT ignored, which phong leaves so.)
    cd "$work" || fail "cd"
    for sig in TERM INT; do
      echo precious > out.exr
      env --default-signal=INT "$phong" render "$src/scenes/02-diffuse.json" -o out.exr --size 4000x3000 \
        --compression zip -q &
      pid=$!
      for _ in $(seq 1 6000); do
        compgen -G ".out.tmp*" > /dev/null && break
        sleep 0.01
      done
      compgen -G ".out.tmp*" > /dev/null || fail "$sig: no temporary seen while writing"
      kill -"$sig" "$pid"
      wait "$pid"
      code=$?
      [ $code -eq $((128 + $(kill -l "$sig"))) ] || fail "$sig: exit $code"
      [ "$(cat out.exr)" = precious ] || fail "$sig: the old file was replaced"
      [ "$(ls -A | tr '\n' ' ')" = "out.exr " ] || fail "$sig: left $(ls -A)"
    done
    ;;
  interrupted_validate_leaves_no_povray_running)
    # SIGINT, SIGTERM or SIGHUP while validate's POV-Ray passes run: phong ends as the signal
    # ends it (130, 143, 129), and no POV-Ray it started runs on, nor a child of one: each is
    # the leader of a process group of its own, killed whole and waited for (they ran on for as
    # long as their renders took). A stand-in for POV-Ray that records its pid and waits in a
    # child (sleep); then the real POV-Ray, through a wrapper that records its pid, on a large
    # image. (`env --default-signal`: a background job of a script starts with SIGINT ignored.)
    # On a failure, what this case started is ended by its pids: each recorded one, its children
    # and its group.
    trap 'for p in $(cat "$work/pids" 2>/dev/null); do kill -KILL $(pgrep -P "$p") "$p" -- -"$p" 2>/dev/null; done; rm -rf "$work"' EXIT
    printf '#!/bin/sh\necho $$ >> "%s/pids"\nsleep 300\n' "$work" > "$work/stand-in"
    printf '#!/bin/sh\necho $$ >> "%s/pids"\nexec "%s" "$@"\n' "$work" "$(command -v povray)" > "$work/wrapper"
    chmod +x "$work/stand-in" "$work/wrapper"
    running() {  # PID: it, a child of it or a process of its group has not ended (a zombie has)
      local q
      for q in "$1" $(pgrep -P "$1") $(pgrep -g "$1"); do
        case "$(ps -o stat= -p "$q")" in Z*|"") ;; *) return 0 ;; esac
      done
      return 1
    }
    for run in "INT stand-in 01-ambient.json 16 12" "TERM stand-in 01-ambient.json 16 12" "HUP stand-in 01-ambient.json 16 12" \
               "INT wrapper showcase.json 1600 1200"; do
      set -- $run
      sig=$1 povray=$work/$2 scene=$src/scenes/$3
      : > "$work/pids"
      PHONG_POVRAY="$povray" env --default-signal=INT,TERM,HUP "$phong" validate "$scene" --report "$work/r-$sig-$2" \
        --width "$4" --height "$5" > "$work/out" 2>&1 &
      pid=$!
      for _ in $(seq 1 6000); do
        [ -s "$work/pids" ] && break
        sleep 0.01
      done
      [ -s "$work/pids" ] || fail "$sig $2: POV-Ray was never started: $(cat "$work/out")"
      sleep 0.3  # the scene's other passes start too
      kill -"$sig" "$pid"
      wait "$pid"
      code=$?
      [ $code -eq $((128 + $(kill -l "$sig"))) ] || fail "$sig $2: exit $code: $(cat "$work/out")"
      for p in $(cat "$work/pids"); do
        for _ in $(seq 1 200); do
          running "$p" || break
          sleep 0.01
        done
        running "$p" && fail "$sig $2: POV-Ray $p runs on: $(ps -o pid,stat,args -p "$(echo "$p" $(pgrep -P "$p") | tr ' ' ,)")"
      done
    done
    true
    ;;
  outputs_never_replace_their_inputs)
    # An output that names one of the command's own inputs, by the same name or another (a
    # link), is refused and the input left as it was: render's scene (a scene file may have any
    # name), export-pov's scene (its OUT.pov or OUT.sh), merge's tiles.
    cp "$src/scenes/02-diffuse.json" "$work/scene.png"
    ln -s scene.png "$work/link.png"
    cp "$work/scene.png" "$work/keep"
    for out in "$work/scene.png" "$work/link.png" "$work/./scene.png"; do
      "$phong" render "$work/scene.png" -o "$out" --size 16x12 2> "$work/err" && fail "render -o $out: exit 0"
      grep -qF "$out: error: is the scene file $work/scene.png: write the image to another file" "$work/err" ||
        fail "render message: $(cat "$work/err")"
    done
    cmp -s "$work/scene.png" "$work/keep" || fail "render replaced its scene"
    cp "$work/keep" "$work/x.pov"
    cp "$work/keep" "$work/y.sh"
    "$phong" export-pov "$work/x.pov" -o "$work/x.pov" 2> "$work/err" && fail "export-pov over its scene: exit 0"
    grep -qF "$work/x.pov: error: is the export's input $work/x.pov" "$work/err" || fail "export message: $(cat "$work/err")"
    "$phong" export-pov "$work/y.sh" -o "$work/y.pov" 2> "$work/err" && fail "export-pov over its scene (.sh): exit 0"
    grep -qF "$work/y.sh: error: is the export's input $work/y.sh" "$work/err" || fail "export message: $(cat "$work/err")"
    cmp -s "$work/x.pov" "$work/keep" && cmp -s "$work/y.sh" "$work/keep" || fail "export-pov replaced its scene"
    [ ! -e "$work/y.pov" ] || fail "export-pov wrote part of the export"
    "$phong" render "$work/keep" --crop 0,0,8,12 -o "$work/t0.exr" --size 16x12 -q || fail "tile 0"
    "$phong" render "$work/keep" --crop 8,0,16,12 -o "$work/t1.exr" --size 16x12 -q || fail "tile 1"
    cp "$work/t0.exr" "$work/t0.keep"
    "$phong" merge "$work/t0.exr" "$work/t1.exr" -o "$work/t0.exr" 2> "$work/err" && fail "merge over a tile: exit 0"
    grep -qF "$work/t0.exr: error: is the tile $work/t0.exr: write the whole image to another file" "$work/err" ||
      fail "merge message: $(cat "$work/err")"
    cmp -s "$work/t0.exr" "$work/t0.keep" || fail "merge replaced a tile"
    "$phong" merge "$work/t0.exr" "$work/t1.exr" -o "$work/whole.exr" || fail "merge to another file"
    ;;
  outputs_through_links_and_read_only_outputs)
    # An output that is a symbolic link is written through: the file it leads to (in its own
    # folder) is replaced and the link stays, for every command's outputs (render, export-pov,
    # merge, import). A read-only output is refused, and for render before the render (at
    # 4096×4096 with 64×64 samples it takes hours: `timeout` exits 124 if phong rendered on).
    scene="$src/scenes/02-diffuse.json"
    mkdir "$work/real" "$work/links"
    echo old > "$work/real/a.png"
    ln -s ../real/a.png "$work/links/a.png"
    "$phong" render "$scene" -o "$work/links/a.png" --size 16x12 2> "$work/err" || fail "render through a link: $(cat "$work/err")"
    [ "$(readlink "$work/links/a.png")" = ../real/a.png ] || fail "render: the link was replaced: $(ls -l "$work/links")"
    "$phong" render "$scene" -o "$work/direct.png" --size 16x12 || fail "direct render"
    cmp -s "$work/real/a.png" "$work/direct.png" || fail "render: the link's target is not the image"
    echo old > "$work/real/s.pov"
    ln -s ../real/s.pov "$work/links/s.pov"
    "$phong" export-pov "$scene" -o "$work/links/s.pov" 2> "$work/err" || fail "export-pov through a link: $(cat "$work/err")"
    [ -L "$work/links/s.pov" ] && grep -q "^camera {" "$work/real/s.pov" || fail "export-pov: $(ls -l "$work/links" "$work/real")"
    "$phong" render "$scene" --crop 0,0,8,12 -o "$work/t0.exr" --size 16x12 -q && \
      "$phong" render "$scene" --crop 8,0,16,12 -o "$work/t1.exr" --size 16x12 -q || fail "tiles"
    ln -s ../real/m.png "$work/links/m.png"
    "$phong" merge "$work/t0.exr" "$work/t1.exr" -o "$work/links/m.png" 2> "$work/err" || fail "merge through a link: $(cat "$work/err")"
    [ -L "$work/links/m.png" ] && cmp -s "$work/real/m.png" "$work/direct.png" || fail "merge: $(ls -l "$work/links" "$work/real")"
    m=/usr/share/assimp/models/glTF2/cameras/Cameras.gltf
    if [ -f "$m" ]; then
      ln -s ../real/c.json "$work/links/c.json"
      "$phong" import "$m" -o "$work/links/c.json" 2> "$work/err" || fail "import through a link: $(cat "$work/err")"
      [ -L "$work/links/c.json" ] && grep -q '"phong-scene"' "$work/real/c.json" || fail "import: $(ls -l "$work/links" "$work/real")"
    fi
    [ "$(ls -A "$work/real" | grep -c tmp)" -eq 0 ] && [ "$(ls -A "$work/links" | grep -c tmp)" -eq 0 ] ||
      fail "temporaries left: $(ls -A "$work/real" "$work/links")"
    # Read-only: refused, the file kept; through a link too.
    echo precious > "$work/ro.png"
    chmod 444 "$work/ro.png"
    ln -s ro.png "$work/ro-link.png"
    for out in ro.png ro-link.png; do
      timeout 120 "$phong" render "$src/scenes/05-all-terms.json" -o "$work/$out" --size 4096x4096 --samples 64 2> "$work/err"
      code=$?
      [ $code -ne 124 ] || fail "$out: rendered on instead of refusing the output"
      [ $code -eq 1 ] || fail "$out: exit $code: $(cat "$work/err")"
      grep -qF "$work/$out: error: is read-only; remove it or make it writable" "$work/err" || fail "$out: message: $(cat "$work/err")"
    done
    echo precious > "$work/ro.pov"
    chmod 444 "$work/ro.pov"
    "$phong" export-pov "$scene" -o "$work/ro.pov" 2> "$work/err" && fail "export-pov over a read-only file: exit 0"
    grep -qxF "$work/ro.pov: error: is read-only; remove it or make it writable" "$work/err" || fail "export-pov: $(cat "$work/err")"
    [ "$(cat "$work/ro.png")" = precious ] && [ "$(cat "$work/ro.pov")" = precious ] || fail "a read-only file was replaced"
    [ -L "$work/ro-link.png" ] || fail "the link to the read-only file was replaced"
    [ ! -e "$work/ro.sh" ] || fail "export-pov wrote part of the export"
    ;;
  unwritable_output_is_refused_before_the_render)
    # At 4096×4096 with 64×64 samples a render takes hours on two cores: each of these outputs
    # must be refused before it (its folder) or within a tile of OpenImageIO's load (its format,
    # its options for that format), not after it. `timeout` exits 124 if phong rendered on.
    touch "$work/file"
    mkdir "$work/folder.png"
    while IFS='|' read -r target options message; do
      # shellcheck disable=SC2086  # the options are words
      timeout 120 "$phong" render "$src/scenes/05-all-terms.json" -o "$target" --size 4096x4096 --samples 64 $options \
        2> "$work/err"
      code=$?
      [ $code -ne 124 ] || fail "$target $options: rendered on instead of refusing the output"
      [ $code -eq 1 ] || fail "$target $options: exit $code, expected 1: $(cat "$work/err")"
      grep -qF "$target: error: $message" "$work/err" || fail "$target $options: message: $(cat "$work/err")"
    done <<TARGETS
$work/no/such/dir/o.png||cannot write: no folder $work/no/such/dir
$work/file/o.png||cannot write: $work/file is not a folder
$work/folder.png||cannot write: $work/folder.png is a folder
$work/o.nosuchformat||no image format for extension ".nosuchformat"
$work/o.png|--layers|--layers needs an OpenEXR output (.exr), got ".png"
$work/o.exr|--bits 8|.exr stores floating point
$work/o.png|--bits 32|.png cannot hold the 32-bit samples --bits asks for (OpenImageIO's png writer would store uint8)
$work/noextension||has no extension to take the image format from
TARGETS
    [ "$(ls -A "$work" | sort | tr '\n' ' ')" = "err file folder.png " ] || fail "stray files: $(ls -A "$work")"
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
    # PNG's and JPEG's writers drop a short write (PNG left a truncated file and exit 0; libjpeg
    # exited the process, which crashed a batch): the file's own failure is reported. 40 KiB
    # of the disk filled, the 24 KiB left hold neither image.
    dd if=/dev/zero of="$work/disk/fill" bs=1k count=40 2>/dev/null
    echo precious > "$work/disk/out.png"
    "$phong" render "$src/scenes/showcase.json" -o "$work/disk/out.png" --size 320x240 2> "$work/err" &&
      fail "png: exit 0 on a full disk"
    grep -qF "$work/disk/out.png: error: cannot write: No space left on device" "$work/err" ||
      fail "png message: $(cat "$work/err")"
    [ "$(cat "$work/disk/out.png")" = precious ] || fail "existing png was touched"
    "$phong" render "$src/scenes/showcase.json" -o "$work/disk/{width}x{height}.jpg" --size 320x240 --size 480x360 \
      2> "$work/err"
    code=$?
    [ $code -eq 1 ] || fail "jpeg batch: exit $code, expected 1: $(cat "$work/err")"
    for size in 320x240 480x360; do
      grep -qF "$work/disk/$size.jpg: error: cannot write: No space left on device" "$work/err" ||
        fail "jpeg message: $(cat "$work/err")"
    done
    # Text files (export-pov's) say the system's reason too (a stream's failure kept none).
    echo precious > "$work/disk/x.pov"
    "$phong" export-pov "$src/scenes/showcase.json" -o "$work/disk/x.pov" 2> "$work/err" && fail "export-pov: exit 0 on a full disk"
    grep -qF ": error: cannot write: No space left on device" "$work/err" || fail "export-pov message: $(cat "$work/err")"
    [ "$(cat "$work/disk/x.pov")" = precious ] || fail "existing pov was touched"
    [ "$(ls -A "$work/disk" | sort | tr '\n' ' ')" = "fill out.exr out.png x.pov " ] || fail "stray files: $(ls -A "$work/disk")"
    ;;
  inf_pixels_clip_in_integer_outputs_with_a_warning)
    # A light of intensity 1e308 is finite in double, but its lit pixels are +inf once stored
    # as float. An integer output stores +inf as its largest sample, as any value above 1: the
    # image is written, with one warning that counts the values; a float output (EXR) would
    # store inf itself and refuses it as before, keeping the old file.
    cat > "$work/s.json" <<'EOF'
{"format": "phong-scene", "version": 1, "output": {"width": 16, "height": 12},
 "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
 "lights": [{"type": "point", "position": [5, 5, 5], "intensity": [1e308, 1, 1]}],
 "materials": {"m": {"color": [1, 1, 1], "kd": 0.7}},
 "objects": [{"type": "sphere", "radius": 1, "material": "m"}]}
EOF
    for out in a.png:8 b.png:16 c.tif:16 d.jpg:8; do
      file=${out%%:*} bits=${out#*:} max=65535
      [ "$bits" = 8 ] && max=255
      "$phong" render "$work/s.json" -o "$work/$file" --bits "$bits" 2> "$work/err" || fail "$file: exit $?: $(cat "$work/err")"
      [ "$(wc -l < "$work/err")" -eq 1 ] || fail "$file: not one line: $(cat "$work/err")"
      grep -qE "^$work/$file: warning: [0-9]+ colour values are \+inf \(the first: channel R of pixel \([0-9]+, [0-9]+\)\), written as $max, the largest sample" "$work/err" ||
        fail "$file: message: $(cat "$work/err")"
      oiiotool "$work/$file" --printstats | grep -q "Stats Max: $max " ||
        fail "$file: no clipped pixel: $(oiiotool "$work/$file" --printstats)"
    done
    for quiet in --quiet --no-warnings; do
      "$phong" render "$work/s.json" -o "$work/q.png" $quiet 2> "$work/err" || fail "$quiet: exit $?"
      [ -s "$work/err" ] && fail "$quiet printed: $(cat "$work/err")"
    done
    echo precious > "$work/e.exr"
    "$phong" render "$work/s.json" -o "$work/e.exr" 2> "$work/err" && fail "exr: exit 0"
    grep -qF "$work/e.exr: error: refusing to write a non-finite value (inf) in channel R at pixel (" "$work/err" ||
      fail "exr message: $(cat "$work/err")"
    [ "$(cat "$work/e.exr")" = precious ] || fail "exr: the old file was replaced"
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
    # --size gets the limit the scene's own size has, before any allocation, naming itself, and
    # the other sizes still render.
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/{width}x{height}.png" --size 16384x16384 --size 8x8 \
      2> "$work/err"
    code=$?
    [ $code -eq 1 ] || fail "exit $code, expected 1: $(cat "$work/err")"
    grep -qF "01-ambient.json: error: --size 16384x16384: image of 16384×16384 pixels is too large (limit 67108864 pixels; its colour layer alone would need 3072 MiB)" "$work/err" ||
      fail "message: $(cat "$work/err")"
    [ -f "$work/8x8.png" ] || fail "the 8x8 image was not rendered"
    [ "$(ls -A "$work" | wc -l)" -eq 2 ] || fail "stray files: $(ls -A "$work")"
    ;;
  scene_over_the_pixel_limit_renders_at_a_smaller_size)
    # The pixel limit holds the size rendered, once the command line has set it: a scene whose
    # own size is over it renders with --size, --width/--height (a --crop of that size too);
    # at its own size it is refused at its "output", and an override over it names itself.
    # Each command that renders or exports it alike. (The loader refused the scene itself.)
    cat > "$work/big.json" <<'EOF'
{"format": "phong-scene", "version": 1, "output": {"width": 16384, "height": 16384},
 "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
 "lights": [{"type": "point", "position": [5, 5, 5]}],
 "materials": {"m": {"kd": 0.7}},
 "objects": [{"type": "sphere", "radius": 1, "material": "m"}]}
EOF
    too_large="image of 16384×16384 pixels is too large (limit 67108864 pixels; its colour layer alone would need 3072 MiB)"
    "$phong" render "$work/big.json" -o "$work/a.png" --size 16x16 2> "$work/err" || fail "--size: exit $?: $(cat "$work/err")"
    "$phong" render "$work/big.json" -o "$work/b.png" --width 16 --height 16 2> "$work/err" ||
      fail "--width --height: exit $?: $(cat "$work/err")"
    cmp -s "$work/a.png" "$work/b.png" || fail "--size and --width --height give other images"
    "$phong" render "$work/big.json" -o "$work/c.exr" --size 16x16 --crop 0,0,8,8 2> "$work/err" ||
      fail "--crop: exit $?: $(cat "$work/err")"
    "$phong" render "$work/big.json" -o "$work/d.png" --width 16 2> "$work/err" ||
      fail "--width alone (16x16384): exit $?: $(cat "$work/err")"
    expect_refused() {  # MESSAGE COMMAND ARGS...
      local message=$1; shift
      "$phong" "$@" > "$work/out" 2> "$work/err"
      local code=$?
      [ $code -ne 0 ] || fail "$*: exit 0"
      grep -qF -- "$message" "$work/out" "$work/err" || fail "$*: message: $(cat "$work/out" "$work/err")"
    }
    expect_refused "$work/big.json#/output: error: $too_large" render "$work/big.json" -o "$work/e.png"
    expect_refused "$work/big.json#/output: error: $too_large" render "$work/big.json" -o "$work/e.png" --crop 0,0,8,8
    expect_refused "$work/big.json: error: --width 8192: image of 8192×16384 pixels is too large" \
      render "$work/big.json" -o "$work/e.png" --width 8192
    expect_refused "$work/big.json#/output: error: $too_large" export-pov "$work/big.json" -o "$work/e.pov"
    expect_refused "$work/big.json#/output: error: $too_large" explain "$work/big.json" 1 1
    expect_refused "ERROR big: $work/big.json#/output: error: $too_large" validate "$work/big.json" --report "$work/r1"
    [ -e "$work/e.png" ] || [ -e "$work/e.pov" ] && fail "written: $(ls "$work")"
    "$phong" export-pov "$work/big.json" -o "$work/f.pov" --width 16 --height 16 || fail "export-pov --width --height"
    "$phong" explain "$work/big.json" 8 8 --width 16 --height 16 > "$work/out" || fail "explain --width --height"
    grep -qF "pixel (8, 8) of 16x16" "$work/out" || fail "explain: $(head -3 "$work/out")"
    if command -v povray > /dev/null; then
      "$phong" validate "$work/big.json" --report "$work/r2" --width 16 --height 16 > "$work/out" 2>&1 ||
        fail "validate --width --height: $(cat "$work/out")"
    fi
    ;;
  export_and_import_say_why_an_output_cannot_be_written)
    # Every command's outputs are held to the same folder checks before anything is written,
    # with their reasons (export-pov and import said only "cannot write file").
    "$phong" export-pov "$src/scenes/01-ambient.json" -o "$work/no/x.pov" 2> "$work/err" && fail "export-pov: exit 0"
    grep -qxF "$work/no/x.pov: error: cannot write: no folder $work/no" "$work/err" || fail "export-pov: $(cat "$work/err")"
    "$phong" export-pov "$src/scenes/validation/04-attenuation.json" -o "$work/no/m.pov" 2> "$work/err" &&
      fail "multi-pass export-pov: exit 0"
    grep -qE "^$work/no/m\.[a-z0-9]+\.pov: error: cannot write: no folder $work/no$" "$work/err" ||
      fail "multi-pass export-pov: $(cat "$work/err")"
    touch "$work/file"
    "$phong" export-pov "$src/scenes/01-ambient.json" -o "$work/file/x.pov" 2> "$work/err" && fail "below a file: exit 0"
    grep -qxF "$work/file/x.pov: error: cannot write: $work/file is not a folder" "$work/err" || fail "below a file: $(cat "$work/err")"
    m=/usr/share/assimp/models/glTF2
    if [ -f "$m/cameras/Cameras.gltf" ]; then
      "$phong" import "$m/cameras/Cameras.gltf" -o "$work/no/c.json" 2> "$work/err" && fail "import: exit 0"
      grep -qxF "$work/no/c.json: error: cannot write: no folder $work/no" "$work/err" || fail "import: $(cat "$work/err")"
    fi
    [ "$(ls -A "$work" | tr '\n' ' ')" = "err file " ] || fail "written: $(ls -A "$work")"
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
    # Every file is named after OUT.pov: another name is refused, not written as OUT.pov.
    mkdir "$work/other"
    for name in out.txt out out.POV; do
      "$phong" export-pov "$src/scenes/01-ambient.json" -o "$work/other/$name" 2> "$work/err" && fail "-o $name: exit 0"
      grep -qxF "$work/other/$name: error: is not a .pov file: the export writes OUT.pov, with OUT.sh and OUT.export.md beside it, so name it out.pov" \
        "$work/err" || fail "-o $name: $(cat "$work/err")"
    done
    [ -z "$(ls -A "$work/other")" ] || fail "written: $(ls -A "$work/other")"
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
  batch_write_failure_is_reported_and_the_rest_written)
    # Images are written behind the renders (app/image_writer.h): a write that fails in the
    # middle of a batch is still reported with its file, counted, and the images after it are
    # written; --stats lines come in the batch's order.
    mkdir "$work/02-diffuse.png"  # a folder where the second image would go: its rename fails
    "$phong" render "$src/scenes/01-ambient.json" "$src/scenes/02-diffuse.json" "$src/scenes/04-specular.json" \
      -o "$work/{scene}.png" --size 24x16 --stats 2> "$work/err"
    [ $? -eq 1 ] || fail "exit code, expected 1: $(cat "$work/err")"
    grep -qF "$work/02-diffuse.png: error: cannot write" "$work/err" || fail "message: $(cat "$work/err")"
    grep -q "phong: 2 images written, 1 failed" "$work/err" || fail "summary: $(cat "$work/err")"
    [ -f "$work/01-ambient.png" ] && [ -f "$work/04-specular.png" ] || fail "files: $(ls -A "$work")"
    [ "$(grep -o '^phong: [^:]*\.png' "$work/err" | tr '\n' ' ')" = "phong: $work/01-ambient.png phong: $work/04-specular.png " ] ||
      fail "stats order: $(cat "$work/err")"
    "$phong" render "$src/scenes/04-specular.json" -o "$work/single.png" --size 24x16 || fail "single render"
    cmp "$work/single.png" "$work/04-specular.png" || fail "the image after the failed one differs from a single render"
    ;;
  mesh_formats_render_the_same_pixels)
    # assimp-testmodels' Wuson in OBJ, PLY, OFF and STL: the same scene rendered from each file,
    # every layer (colour, terms, normal, depth, object id) within 1e-5 of the OBJ's image, with
    # flat and with smooth (angle-weighted, computed from the triangles) normals.
    m=/usr/share/assimp/models
    [ -f "$m/PLY/Wuson.ply" ] || { echo "SKIP: no assimp-testmodels"; exit 77; }
    for shading in flat smooth; do
      for f in OBJ/WusonOBJ.obj PLY/Wuson.ply OFF/Wuson.off STL/Wuson.stl; do
        cat > "$work/s.json" <<EOF
{"format": "phong-scene", "version": 1, "output": {"width": 160, "height": 120},
 "camera": {"position": [4, 1.5, 3], "look_at": [0, 0.7, 0], "fov": 40},
 "lights": [{"type": "point", "position": [5, 5, 5]}], "materials": {"m": {"kd": 0.7, "ks": 0.3}},
 "objects": [{"type": "mesh", "file": "$m/$f", "material": "m", "shading": "$shading"}]}
EOF
        "$phong" render "$work/s.json" -o "$work/$(basename "$f").$shading.exr" --layers 2> "$work/err" || fail "$f: $(cat "$work/err")"
      done
      for f in Wuson.ply Wuson.off Wuson.stl; do
        idiff -fail 1e-5 "$work/WusonOBJ.obj.$shading.exr" "$work/$f.$shading.exr" > "$work/diff" || fail "$f $shading: $(cat "$work/diff")"
      done
    done
    # The model covers pixels (object id 0), not only background.
    oiiotool "$work/WusonOBJ.obj.smooth.exr" --ch id --printstats | grep -q "Stats Max: 0.000000" || fail "the model is not in view"
    ;;
  import_gltf_then_render)
    # phong import of the package's 2CylinderEngine.glb (a camera, 29 meshes, no lights), then
    # phong render of the scene it writes; every note printed is a line of the scene's
    # description; the scene validates against the schema. Errors exit 1 and write nothing.
    m=/usr/share/assimp/models/glTF2
    [ -f "$m/cameras/Cameras.gltf" ] || { echo "SKIP: no assimp-testmodels"; exit 77; }
    mkdir "$work/out"
    "$phong" import "$m/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" -o "$work/out/engine.json" 2> "$work/err" ||
      fail "import: exit $?: $(cat "$work/err")"
    grep -qF "2CylinderEngine.glb#/cameras/0/perspective: note: znear" "$work/err" || fail "no camera note: $(cat "$work/err")"
    grep -qF "2CylinderEngine.glb: note: the file has no lights" "$work/err" || fail "no headlight note: $(cat "$work/err")"
    /usr/bin/python3 - "$work/out/engine.json" "$work/err" <<'PY' || fail "notes and description differ"
import json, sys
scene = json.load(open(sys.argv[1]))
description = scene["description"].split("\n")
notes = [l for l in open(sys.argv[2]).read().splitlines() if ": note: " in l]
assert notes, "no notes"
for line in notes:
    location, message = line.split(": note: ", 1)
    pointer = location.split("#", 1)[1] if "#" in location else ""
    assert (f"#{pointer}: {message}" if pointer else message) in description, line
assert len(description) == len(notes) + 1, (len(description), len(notes))
assert all(o["file"].endswith("2CylinderEngine.glb") and not o["file"].startswith("/") for o in scene["objects"])
PY
    /usr/bin/python3 "$src/tests/scene/validate_schema.py" --schema "$src/scenes/phong-scene.schema.json" --valid "$work/out" \
      > "$work/schema" 2>&1 || fail "schema: $(cat "$work/schema")"
    "$phong" render "$work/out/engine.json" -o "$work/engine.exr" --layers --width 96 --height 96 2> "$work/err" ||
      fail "render: $(cat "$work/err")"
    oiiotool "$work/engine.exr" --ch id --printstats | grep -q "Stats Max: [1-9]" || fail "no object in view"
    # A camera that is not there: the names there are; an existing output is kept.
    echo precious > "$work/out/keep.json"
    "$phong" import "$m/cameras/Cameras.gltf" -o "$work/out/keep.json" --camera nope 2> "$work/err"
    [ $? -eq 1 ] || fail "unknown camera: exit code"
    grep -qF "Cameras.gltf: error: no camera or camera node is named \"nope\" in scene 0, nor is it a camera's number; its cameras: camera 0 at node 1 and camera 1 at node 2" \
      "$work/err" || fail "message: $(cat "$work/err")"
    [ "$(cat "$work/out/keep.json")" = precious ] || fail "existing output was touched"
    # Its cameras and their nodes have no names: the second is picked by its number.
    "$phong" import "$m/cameras/Cameras.gltf" -o "$work/out/cam1.json" --camera 1 2> "$work/err" || fail "camera 1: $(cat "$work/err")"
    "$phong" import "$m/cameras/Cameras.gltf" -o "$work/out/cam0.json" 2> "$work/err" || fail "camera 0: $(cat "$work/err")"
    /usr/bin/python3 -c 'import json, sys; a, b = (json.load(open(f))["camera"] for f in sys.argv[1:]); assert a != b, a' \
      "$work/out/cam0.json" "$work/out/cam1.json" || fail "camera 1 is camera 0"
    rm "$work/out/cam0.json" "$work/out/cam1.json"
    "$phong" import "$m/MissingBin/BoxTextured.gltf" -o "$work/out/missing.json" 2> "$work/err" && fail "missing .bin: exit 0"
    grep -qF "MissingBin/BoxTextured.gltf: error: the glTF reader (tinygltf) cannot read it: File not found" "$work/err" ||
      fail "message: $(cat "$work/err")"
    [ "$(ls -A "$work/out" | tr '\n' ' ')" = "engine.json keep.json " ] || fail "stray files: $(ls -A "$work/out")"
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
  validate_retries_povray_startup_timeouts)
    # POV-Ray 3.7 gives up on a loaded machine when its render thread is slow to start ("Timed
    # out waiting for worker thread startup", exit 1): validate starts such a run again, up to 3
    # times in all. A POV-Ray that times out on the first run of every pass passes; one that
    # always times out is an error after the third attempt, and one that fails otherwise is not
    # retried.
    scene="$src/scenes/validation/01-sphere-plane.json"
    real=$(command -v povray)
    fake() {  # NAME CONDITION [EXIT MESSAGE]: a POV-Ray that fails while CONDITION holds ($n: its run of this pass)
      cat > "$work/$1" <<EOF
#!/bin/sh
for a in "\$@"; do case "\$a" in +O*) out="\${a#+O}";; esac; done
n=\$(cat "\$out.runs" 2>/dev/null || echo 0); n=\$((n + 1)); echo \$n > "\$out.runs"
if $2; then echo "${4:-Timed out waiting for worker thread startup}"; exit ${3:-1}; fi
exec "$real" "\$@"
EOF
      chmod +x "$work/$1"
    }
    fake once '[ $n -eq 1 ]'
    PHONG_POVRAY="$work/once" "$phong" validate "$scene" --report "$work/r1" --width 32 --height 24 > "$work/out1" 2>&1 ||
      fail "timed out once per pass: exit $?: $(cat "$work/out1")"
    grep -q "^PASS 01-sphere-plane" "$work/out1" || fail "no PASS: $(cat "$work/out1")"
    [ "$(cat "$work"/r1/01-sphere-plane/*.runs | sort -u)" = 2 ] || fail "each pass should have run twice"
    fake always 'true'
    PHONG_POVRAY="$work/always" "$phong" validate "$scene" --report "$work/r2" --width 32 --height 24 > "$work/out2" 2>&1
    code=$?
    [ $code -eq 2 ] || fail "always timing out: exit $code, expected 2: $(cat "$work/out2")"
    grep -q "POV-Ray exited with status 1 (attempt 3)" "$work/out2" || fail "no third attempt named: $(cat "$work/out2")"
    fake other 'true' 3 "Parse Error: no such file"
    PHONG_POVRAY="$work/other" "$phong" validate "$scene" --report "$work/r3" --width 32 --height 24 > "$work/out3" 2>&1
    grep -q "POV-Ray exited with status 3;" "$work/out3" || fail "another failure: $(cat "$work/out3")"
    [ "$(cat "$work"/r3/01-sphere-plane/*.runs | sort -u)" = 1 ] || fail "another failure was retried"
    ;;
  validate_progress_on_a_terminal_only)
    # On a terminal (script(1) gives it one) a progress line counts scenes and POV-Ray passes;
    # piped, nothing but the results.
    scene="$src/scenes/validation/01-sphere-plane.json"
    script -qec "'$phong' validate '$scene' --report '$work/r' --width 16 --height 12" /dev/null > "$work/tty" 2>&1 ||
      fail "on a terminal: exit $?: $(cat "$work/tty")"
    grep -q "validate \[[#.]*\] [0-9]*% [01]/1 scenes, [0-9]*/[0-9]* passes" "$work/tty" || fail "no progress line: $(cat -v "$work/tty")"
    "$phong" validate "$scene" --report "$work/r" --width 16 --height 12 > "$work/pipe" 2>&1 || fail "piped: exit $?"
    grep -q "passes" "$work/pipe" && fail "progress when not on a terminal: $(cat "$work/pipe")"
    # Asked for: JSON lines, the last with every scene done.
    "$phong" validate "$scene" --report "$work/r" --width 16 --height 12 --progress json > /dev/null 2> "$work/json" ||
      fail "--progress json: exit $?"
    tail -n 1 "$work/json" | grep -q '"progress": "validate", "scenes": 1, "scenes_total": 1, "passes": \([0-9]*\), "passes_total": \1,' ||
      fail "last JSON line: $(cat "$work/json")"
    ;;
  render_progress_bar_on_a_terminal_json_when_asked)
    # On a terminal: a bar of tiles with the time left, rewritten in place (\r) and erased at
    # the end; piped: nothing on stderr; --progress json: JSON lines, tiles counting up to all
    # 1200 (640x480 in 16-pixel tiles: 40 x 30), the last one done; --quiet: nothing.
    scene="$src/scenes/showcase.json"
    script -qec "'$phong' render '$scene' -o '$work/a.png' --size 640x480 --threads 1" /dev/null > "$work/tty" 2>&1 ||
      fail "on a terminal: exit $?: $(cat -v "$work/tty")"
    grep -q $'\r\033\[Krender .*a.png \[[#.]*\] [0-9]*% [0-9]*/1200 tiles, [0-9.]* s' "$work/tty" ||
      fail "no progress bar: $(cat -v "$work/tty")"
    "$phong" render "$scene" -o "$work/a.png" --size 64x48 2> "$work/err" || fail "piped: exit $?"
    [ -s "$work/err" ] && fail "stderr when not a terminal: $(cat "$work/err")"
    "$phong" render "$scene" -o "$work/a.png" --size 640x480 --threads 1 --progress json 2> "$work/json" || fail "json: exit $?"
    python3 - "$work/json" <<'PY' || fail "JSON progress: $(cat "$work/json")"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert lines, "no lines"
done = [l["tiles"] for l in lines]
assert all(l["progress"] == "render" and l["item"].endswith("a.png") and l["tiles_total"] == 1200 for l in lines), lines
assert done == sorted(done) and done[-1] == 1200 and lines[-1]["remaining_s"] == 0, done
assert all(l["elapsed_s"] >= 0 for l in lines)
PY
    # A scene that warns (its light is behind the surface on purpose): the warning, then not with --quiet.
    "$phong" render "$src/scenes/validation/10-light-behind-surface.json" -o "$work/b.png" --size 64x48 2> "$work/err" ||
      fail "warning scene: exit $?"
    grep -q "warning:" "$work/err" || fail "scene 10 no longer warns, so --quiet is not tested: $(cat "$work/err")"
    script -qec "'$phong' render '$src/scenes/validation/10-light-behind-surface.json' -o '$work/b.png' --size 64x48 --quiet" /dev/null > "$work/tty" 2>&1 ||
      fail "--quiet: exit $?"
    [ -s "$work/tty" ] && fail "--quiet printed: $(cat -v "$work/tty")"
    ;;
  compare_progress_json)
    scene="$src/scenes/05-all-terms.json"
    "$phong" render "$scene" -o "$work/a.png" --width 64 --height 48 || fail "render"
    "$phong" compare "$scene" "$work/a.png" --progress json > /dev/null 2> "$work/json" || fail "compare: exit $?"
    tail -n 1 "$work/json" | grep -q '"progress": "compare", "item": ".*a.png", "tiles": 12, "tiles_total": 12' ||
      fail "last JSON line: $(cat "$work/json")"
    # An image that fails (mirrored) is diagnosed after the tiles: its steps as an item of their
    # own, counted up to their total.
    oiiotool "$work/a.png" --flop -o "$work/m.png" || fail "oiiotool --flop"
    "$phong" compare "$scene" "$work/m.png" --progress json > "$work/out" 2> "$work/json" && fail "mirrored: passed"
    grep -q "diagnosis: mirrored" "$work/out" || fail "mirrored: $(cat "$work/out")"
    python3 - "$work/json" <<'PY' || fail "diagnosis progress: $(cat "$work/json")"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
tiles = [l for l in lines if not l["item"].endswith("(diagnosis)")]
steps = [l for l in lines if l["item"].endswith("m.png (diagnosis)")]
assert tiles and tiles[-1]["tiles"] == tiles[-1]["tiles_total"] == 12, tiles
assert lines.index(steps[0]) > lines.index(tiles[-1]), lines
done = [l["steps"] for l in steps]
assert done == sorted(done) and done[-1] == steps[-1]["steps_total"] > 1 and steps[-1]["remaining_s"] == 0, done
PY
    ;;
  crop_tiles_merge_into_the_whole_image)
    # Tiles not aligned to the renderer's 16-pixel tiles, of uneven sizes, merged in any order:
    # the same bytes as the whole render, for float EXR, half EXR with every layer and zip, and
    # PNG from float tiles. A tile is an EXR whose data window is the crop and whose display
    # window is the whole image.
    scene="$src/scenes/showcase.json"
    for variant in "float:" "half:--bits 16 --layers --compression zip"; do
      name=${variant%%:*} opts=${variant#*:}
      "$phong" render "$scene" -o "$work/whole-$name.exr" --size 97x61 $opts || fail "$name: whole render"
      n=0
      for crop in 0,0,50,30 50,0,97,30 0,30,13,61 13,30,97,61; do
        "$phong" render "$scene" -o "$work/tile-$name-$n.exr" --size 97x61 --crop $crop $opts || fail "$name: tile $crop"
        n=$((n + 1))
      done
      "$phong" merge "$work/tile-$name-3.exr" "$work/tile-$name-1.exr" "$work/tile-$name-0.exr" "$work/tile-$name-2.exr" \
        -o "$work/merged-$name.exr" || fail "$name: merge exit $?"
      cmp "$work/whole-$name.exr" "$work/merged-$name.exr" || fail "$name: the merged EXR differs from the whole render"
    done
    oiiotool --info -v "$work/tile-float-3.exr" > "$work/info"
    grep -q "84 x   31, 3 channel, float openexr" "$work/info" || fail "tile size: $(cat "$work/info")"
    grep -q "pixel data origin: x=13, y=30" "$work/info" || fail "tile origin: $(cat "$work/info")"
    grep -q "full/display size: 97 x 61" "$work/info" || fail "display window: $(cat "$work/info")"
    "$phong" render "$scene" -o "$work/whole.png" --size 97x61 || fail "whole png"
    "$phong" merge "$work"/tile-float-*.exr -o "$work/merged.png" || fail "merge to png"
    cmp "$work/whole.png" "$work/merged.png" || fail "the merged PNG differs from the whole render's"
    ;;
  merge_refuses_gaps_overlaps_and_mismatches)
    # Each refused with the reason, exit 1, and the output left as it was.
    scene="$src/scenes/01-ambient.json"
    tile() { "$phong" render "$scene" -o "$work/$1.exr" --size 40x30 --crop $2 ${3:-} || fail "tile $1"; }
    tile left 0,0,20,30; tile right 20,0,40,30; tile wide 10,0,40,30; tile half16 20,0,40,30 "--bits 16"
    "$phong" render "$scene" -o "$work/other.exr" --size 41x30 --crop 20,0,41,30 || fail "other size"
    "$phong" render "$scene" -o "$work/whole.png" --size 40x30 || fail "png"
    echo precious > "$work/out.exr"
    expect_refused() {  # MESSAGE TILES...
      local message=$1; shift
      "$phong" merge "$@" -o "$work/out.exr" 2> "$work/err"
      local code=$?
      [ $code -eq 1 ] || fail "merge $*: exit $code: $(cat "$work/err")"
      grep -qF -- "$message" "$work/err" || fail "merge $*: message: $(cat "$work/err")"
      [ "$(cat "$work/out.exr")" = precious ] || fail "merge $*: the output was touched"
    }
    expect_refused "the tiles cover 600 of the image's 1200 pixels; the first left out is (20, 0)" "$work/left.exr"
    expect_refused "wide.exr: error: its window 10,0,40,30 overlaps $work/left.exr's 0,0,20,30" "$work/left.exr" "$work/wide.exr"
    expect_refused "other.exr: error: is a tile of a 41x30 image; $work/left.exr of a 40x30 one" "$work/left.exr" "$work/other.exr"
    expect_refused "half16.exr: error: holds half samples, $work/left.exr float: render every tile with the same --bits" \
      "$work/left.exr" "$work/half16.exr"
    expect_refused "whole.png: error: a tile must be an OpenEXR file" "$work/whole.png"
    # Tiles of another image of the same size: another scene, other samples (phong:image).
    "$phong" render "$src/scenes/02-diffuse.json" -o "$work/scene2.exr" --size 40x30 --crop 20,0,40,30 || fail "scene 2"
    "$phong" render "$scene" -o "$work/samples2.exr" --size 40x30 --crop 20,0,40,30 --samples 2 || fail "samples 2"
    expect_refused "scene2.exr: error: is a tile of another image than $work/left.exr" "$work/left.exr" "$work/scene2.exr"
    expect_refused "samples2.exr: error: is a tile of another image than $work/left.exr" "$work/left.exr" "$work/samples2.exr"
    expect_refused "cannot read image" "$work/left.exr" "$work/missing.exr"
    # A file's display window is held to the renderer's limit before anything is allocated.
    oiiotool --create 10x10 3 -d float --fullsize 20000x20000+0+0 -o "$work/huge.exr" || fail "oiiotool"
    expect_refused "huge.exr: error: its whole image (display window) is 20000x20000: sides must be 1 to 16384" "$work/huge.exr"
    "$phong" merge "$work/left.exr" "$work/right.exr" -o "$work/out.exr" || fail "a good pair: exit $?"
    [ "$(ls -A "$work" | grep -c tmp)" -eq 0 ] || fail "stray files: $(ls -A "$work")"
    ;;
  crop_and_shard_values_are_checked)
    scene="$src/scenes/01-ambient.json"
    expect_error() {  # MESSAGE ARGS...
      local message=$1; shift
      "$phong" render "$scene" -o "$work/x.png" --size 40x30 "$@" 2> "$work/err"
      local code=$?
      [ $code -eq 1 ] || fail "$*: exit $code: $(cat "$work/err")"
      grep -qF -- "$message" "$work/err" || fail "$*: message: $(cat "$work/err")"
      [ -e "$work/x.png" ] && fail "$*: wrote an image"
      return 0
    }
    # A value of the wrong form is command-line misuse (misuse_exits_1_with_the_usage_line); one
    # that does not fit the image is bad input.
    expect_error "--crop 0,0,41,30: error: is not a window of $work/x.png's 40x30 pixels: need 0 ≤ X0 < X1 ≤ 40" --crop 0,0,41,30
    expect_error "--crop 5,5,5,9: error: is not a window" --crop 5,5,5,9
    # A shard with no image of the batch: nothing to do, said so, exit 0.
    "$phong" render "$scene" -o "$work/x.png" --shard 1/2 2> "$work/err" || fail "empty shard: exit $?"
    grep -qF "no image of this batch of 1 is this shard's" "$work/err" || fail "empty shard: $(cat "$work/err")"
    [ -e "$work/x.png" ] && fail "the empty shard wrote an image"
    ;;
  shards_together_render_exactly_the_batch)
    # 3 scenes x 2 sizes = 6 images; 4 shards: 0/4 has images 0 and 4, 1/4 has 1 and 5, 2/4 has
    # 2 and 3/4 has 3. Together the same files, byte for byte, and each image once.
    scenes=("$src/scenes/01-ambient.json" "$src/scenes/02-diffuse.json" "$src/scenes/05-all-terms.json")
    mkdir "$work/batch" "$work/shards"
    "$phong" render "${scenes[@]}" -o "$work/batch/{scene}-{width}x{height}.png" --size 32x24 --size 20x10 || fail "batch"
    for i in 0 1 2 3; do
      "$phong" render "${scenes[@]}" -o "$work/shards/{scene}-{width}x{height}.png" --size 32x24 --size 20x10 \
        --shard $i/4 --stats 2> "$work/err-$i" || fail "shard $i/4: exit $?"
    done
    grep -q "phong: 2 images written, 0 failed" "$work/err-0" || fail "shard 0/4: $(cat "$work/err-0")"
    [ "$(ls "$work/batch")" = "$(ls "$work/shards")" ] || fail "files: $(ls "$work/batch") / $(ls "$work/shards")"
    [ "$(ls "$work/batch" | wc -l)" -eq 6 ] || fail "not 6 images"
    for f in "$work"/batch/*; do cmp "$f" "$work/shards/${f##*/}" || fail "${f##*/} differs"; done
    ;;
  compare_exit_status_0_to_4)
    # idiff's exit status: 0 pass, 1 warning, 2 failure, 3 sizes differ, 4 a file cannot be read.
    scene="$src/scenes/05-all-terms.json"
    "$phong" render "$scene" -o "$work/a.png" --width 64 --height 48 || fail "render"
    "$phong" compare "$scene" "$work/a.png" > "$work/out" 2>&1
    code=$?
    [ $code -eq 0 ] || fail "phong's own image: exit $code: $(cat "$work/out")"
    [ "$(tail -n 1 "$work/out")" = PASS ] || fail "last line: $(tail -n 1 "$work/out")"
    grep -q "decoded as srgb" "$work/out" || fail "8-bit PNG not decoded as sRGB: $(cat "$work/out")"
    # Read as linear, every interior pixel is far off: a failure; allowed on 100 % of them, a warning.
    "$phong" compare "$scene" "$work/a.png" --encoding linear > "$work/out" 2>&1
    code=$?
    [ $code -eq 2 ] || fail "--encoding linear: exit $code: $(cat "$work/out")"
    [ "$(tail -n 1 "$work/out")" = FAILURE ] || fail "last line: $(tail -n 1 "$work/out")"
    grep -q "inspect: phong explain .*05-all-terms.json [0-9]* [0-9]* --width 64 --height 48" "$work/out" ||
      fail "no explain hint: $(cat "$work/out")"
    "$phong" compare "$scene" "$work/a.png" --encoding linear --fail-percent 100 > "$work/out" 2>&1
    code=$?
    [ $code -eq 1 ] || fail "--fail-percent 100: exit $code: $(cat "$work/out")"
    [ "$(tail -n 1 "$work/out")" = WARNING ] || fail "last line: $(tail -n 1 "$work/out")"
    # Another aspect ratio than the scene's 4:3.
    "$phong" render "$scene" -o "$work/wide.png" --width 64 --height 20 || fail "render wide"
    "$phong" compare "$scene" "$work/wide.png" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 3 ] || fail "another aspect: exit $code: $(cat "$work/out" "$work/err")"
    grep -qF "wide.png: error: the image is 64x20, but the scene's output is 480x360" "$work/err" || fail "message: $(cat "$work/err")"
    # An image that is not one, and a scene that does not exist or does not parse.
    echo junk > "$work/junk.png"
    "$phong" compare "$scene" "$work/junk.png" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 4 ] || fail "unreadable image: exit $code: $(cat "$work/err")"
    grep -q "junk.png: error: cannot read image" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" compare "$work/none.json" "$work/a.png" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 4 ] || fail "missing scene: exit $code: $(cat "$work/err")"
    grep -q "none.json: error:" "$work/err" || fail "message: $(cat "$work/err")"
    printf '{\n  "format": "phong-scene",\n  "version": 1,,\n}\n' > "$work/s.json"
    "$phong" compare "$work/s.json" "$work/a.png" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 4 ] || fail "bad scene: exit $code: $(cat "$work/err")"
    grep -q "s.json:3:16: error: syntax error" "$work/err" || fail "not located: $(cat "$work/err")"
    ;;
  compare_writes_its_reports)
    scene="$src/scenes/05-all-terms.json"
    "$phong" render "$scene" -o "$work/a.png" --width 64 --height 48 || fail "render"
    # A renderer that encodes twice (sRGB on sRGB): oiiotool's --powc 0.4545 on the display values.
    oiiotool "$work/a.png" --powc 0.4545 -d uint8 -o "$work/bad.png" || fail "oiiotool"
    "$phong" compare "$scene" "$work/bad.png" --report "$work/r" > "$work/out" 2>&1
    code=$?
    [ $code -eq 2 ] || fail "exit $code: $(cat "$work/out")"
    for f in report.json report.md report.html heatmap.png phong.png image.png; do
      [ -f "$work/r/$f" ] || fail "no $f: $(ls "$work/r")"
    done
    python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r["status"]=="FAILURE" and r["exit_status"]==2 and isinstance(r["diagnosis"], list) and r["thresholds"]["fail_lsb"]==1 and r["worst"][0]["explain"].startswith("phong explain"), r' "$work/r/report.json" ||
      fail "report.json"
    grep -q "^report: $work/r/report.html" "$work/out" || fail "no report line: $(cat "$work/out")"
    ;;
  explain_text_names_the_object_and_lights)
    scene="$src/scenes/08-cylinder-cone-disc.json"
    "$phong" explain "$scene" 200 240 --sample 4 > "$work/out" 2> "$work/err" || fail "exit $?: $(cat "$work/err")"
    grep -qF "pixel (200, 240) of 640x480, 3×3 samples" "$work/out" || fail "no pixel line: $(cat "$work/out")"
    grep -qE "^value  [0-9.e-]+ [0-9.e-]+ [0-9.e-]+" "$work/out" || fail "no value line: $(cat "$work/out")"
    grep -qF "sample 4 (column 1, row 1) at (200.5, 240.5)" "$work/out" || fail "not sample 4: $(cat "$work/out")"
    [ "$(grep -c "^sample " "$work/out")" -eq 1 ] || fail "--sample 4 shows other samples: $(cat "$work/out")"
    grep -qF 'hit      object 1 "pillar" (cylinder) at t' "$work/out" || fail "object not named: $(cat "$work/out")"
    grep -qF 'light 0 "key" (point, none): lit' "$work/out" || fail "light 0 not named: $(cat "$work/out")"
    grep -qF 'light 1 "rim" (point, pov_fade): contributes nothing: behind the surface (N·L = -' "$work/out" ||
      fail "light 1 not explained: $(cat "$work/out")"
    grep -qE "^  ambient +[0-9.e-]+ +[0-9.e-]+ +[0-9.e-]+$" "$work/out" || fail "no ambient row: $(cat "$work/out")"
    # Every sample without --sample; a shadowed light names its occluder.
    "$phong" explain "$src/scenes/showcase.json" 330 300 > "$work/all" || fail "showcase: exit $?"
    [ "$(grep -c "^sample " "$work/all")" -eq 4 ] || fail "not 4 samples: $(cat "$work/all")"
    grep -qF 'contributes nothing: shadowed' "$work/all" || fail "no shadow: $(cat "$work/all")"
    grep -qF 'blocked, nearest occluder object 1 "ball" (sphere) at t' "$work/all" || fail "occluder not named: $(cat "$work/all")"
    grep -qE "^pixel +[0-9.e-]+ +[0-9.e-]+ +[0-9.e-]+  \(Σ / 4, as float\)" "$work/all" || fail "no pixel row: $(cat "$work/all")"
    ;;
  explain_json_value_is_the_rendered_pixel)
    # The JSON value equals, bit for bit, what `phong render` writes to a 32-bit EXR at that
    # pixel (read through oiiotool: the pixel cut out into an uncompressed float TIFF). Also:
    # each sample's terms add up to its value in the order shade forms them, and the mean of
    # the samples, rounded to float, is the value.
    command -v oiiotool > /dev/null || { echo "SKIP: oiiotool is needed"; exit 77; }
    for spec in "showcase.json 330 300" "showcase.json 0 0" "showcase.json 400 330" "08-cylinder-cone-disc.json 200 240" \
                "validation/07-antialias-3x3.json 60 45" "validation/04-attenuation.json 30 100"; do
      set -- $spec
      name=$(basename "$1" .json)
      [ -f "$work/$name.exr" ] || "$phong" render "$src/scenes/$1" -o "$work/$name.exr" --bits 32 || fail "render $1"
      "$phong" explain "$src/scenes/$1" "$2" "$3" --json > "$work/e.json" || fail "explain $spec: exit $?"
      oiiotool "$work/$name.exr" --cut "1x1+$2+$3" -d float --compression none -o "$work/p.tif" || fail "oiiotool $spec"
      /usr/bin/python3 - "$work/e.json" "$work/p.tif" "$2" "$3" <<'PY' || fail "$spec: $(cat "$work/e.json" | head -40)"
import json, struct, sys
e = json.load(open(sys.argv[1]))
assert e["x"] == int(sys.argv[3]) and e["y"] == int(sys.argv[4]), (e["x"], e["y"])
b = open(sys.argv[2], "rb").read()
en = {b"II": "<", b"MM": ">"}[b[:2]]
ifd = struct.unpack(en + "I", b[4:8])[0]
tags = {}
for i in range(struct.unpack(en + "H", b[ifd:ifd + 2])[0]):
    tag, typ, cnt = struct.unpack(en + "HHI", b[ifd + 2 + 12 * i:ifd + 10 + 12 * i])
    raw = b[ifd + 10 + 12 * i:ifd + 14 + 12 * i]
    tags[tag] = struct.unpack(en + "H", raw[:2])[0] if typ == 3 else struct.unpack(en + "I", raw)[0]
assert tags[256] == 1 and tags[257] == 1 and tags[277] == 3 and tags[259] == 1 and tags.get(284, 1) == 1, tags
assert tags[279] == 12, tags  # three float32
rendered = list(struct.unpack(en + "3f", b[tags[273]:tags[273] + 12]))
assert e["value"] == rendered, ("explain", e["value"], "render", rendered)
n = e["samples_per_side"]
assert len(e["samples"]) == n * n
total = [0.0, 0.0, 0.0]
for s in e["samples"]:
    if s["hit"]["object"] >= 0:
        d = [0.0, 0.0, 0.0]
        sp = [0.0, 0.0, 0.0]
        for l in s["lights"]:
            d = [d[c] + l["diffuse"][c] for c in range(3)]
            sp = [sp[c] + l["specular"][c] for c in range(3)]
            assert l["shadowed"] == (l["occluder"] >= 0), l
        assert d == s["diffuse"] and sp == s["specular"], (d, s["diffuse"], sp, s["specular"])
        v = [s["ambient"][c] + d[c] + sp[c] for c in range(3)]
        assert v == s["value"], (v, s["value"])
    total = [total[c] + s["value"][c] for c in range(3)]
mean = [struct.unpack("f", struct.pack("f", t * (1.0 / (n * n))))[0] for t in total]
assert mean == e["value"], (mean, e["value"])
PY
    done
    # --sample K: one sample, the pixel's value still the whole pixel's.
    "$phong" explain "$src/scenes/showcase.json" 330 300 --json > "$work/all.json" || fail "all samples"
    "$phong" explain "$src/scenes/showcase.json" 330 300 --json --sample 3 > "$work/k.json" || fail "--sample 3"
    /usr/bin/python3 -c 'import json,sys; a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2])); assert len(a["samples"])==1 and a["samples"][0]["index"]==3 and a["samples"][0]==b["samples"][3] and a["value"]==b["value"]' \
      "$work/k.json" "$work/all.json" || fail "--sample 3 is not sample 3 of the whole"
    ;;
  explain_errors_exit_1)
    scene="$src/scenes/showcase.json"
    "$phong" explain "$scene" 640 0 > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 1 ] || fail "x outside: exit $code"
    grep -qF "showcase.json: error: pixel (640, 0) is outside the 640x400 image: x must be in 0…639 and y in 0…399" "$work/err" ||
      fail "message: $(cat "$work/err")"
    [ -s "$work/out" ] && fail "output beside the error: $(cat "$work/out")"
    "$phong" explain "$scene" 3 -1 2> "$work/err" > /dev/null
    [ $? -eq 1 ] || fail "y outside: exit code"
    grep -qF "pixel (3, -1) is outside the 640x400 image" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" explain "$scene" 3 4 --width 3 2> "$work/err" > /dev/null
    [ $? -eq 1 ] || fail "x outside the --width: exit code"
    grep -qF "pixel (3, 4) is outside the 3x400 image" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" explain "$scene" 3 4 --sample 4 2> "$work/err" > /dev/null
    [ $? -eq 1 ] || fail "sample outside: exit code"
    grep -qF -- "--sample 4: error: the pixel has 2×2 = 4 samples: K must be in 0…3" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" explain "$scene" 3 4 --samples 3 --sample 8 > /dev/null || fail "--samples 3 has a sample 8"
    printf '{ "format": "phong-scene", "version": 1, "objects": [ { "type": "sphere", "radius": -1, "material": {} } ] }' > "$work/bad.json"
    "$phong" explain "$work/bad.json" 0 0 2> "$work/err" > /dev/null
    [ $? -eq 1 ] || fail "bad scene: exit code"
    grep -qF "$work/bad.json#/objects/0/radius: error: expected a number > 0, got -1" "$work/err" || fail "message: $(cat "$work/err")"
    printf '{\n  "format": "phong-scene",\n  "version": 1,,\n}\n' > "$work/s.json"
    "$phong" explain "$work/s.json" 0 0 2> "$work/err" > /dev/null
    [ $? -eq 1 ] || fail "syntax error: exit code"
    grep -q "s.json:3:16: error: syntax error" "$work/err" || fail "message: $(cat "$work/err")"
    ;;
  explain_command_printed_by_validate_works)
    # validate names an unexplained pixel with "phong explain SCENE X Y" (on stderr and in
    # report.json): that command, run as printed, explains that pixel. At the scene's own size,
    # since the printed command carries no --width/--height.
    command -v povray > /dev/null || { echo "SKIP: povray is needed"; exit 77; }
    scene="$src/scenes/validation/01-sphere-plane.json"
    real=$(command -v povray)
    printf '#!/bin/sh\nset -e\nfor a in "$@"; do case "$a" in +O*) out="${a#+O}";; esac; done\n"%s" "$@"\ncase "$out" in *-id.png) ;; *) oiiotool "$out" --fill:color=1,1,1 1x1+3+2 -d uint16 -o "$out";; esac\n' "$real" > "$work/povray"
    chmod +x "$work/povray"
    PHONG_POVRAY="$work/povray" "$phong" validate "$scene" --report "$work/r" > "$work/out" 2>&1
    [ $? -eq 1 ] || fail "the scene did not fail: $(cat "$work/out")"
    printed=$(sed -n 's/.*(inspect: \(phong explain [^)]*\)).*/\1/p' "$work/out" | head -n 1)
    [ -n "$printed" ] || fail "no explain command: $(cat "$work/out")"
    in_report=$(/usr/bin/python3 -c '
import json, sys
def walk(v):
    if isinstance(v, dict):
        for k, x in v.items():
            if k == "explain" and isinstance(x, str) and x: yield x
            else: yield from walk(x)
    elif isinstance(v, list):
        for x in v: yield from walk(x)
print(next(walk(json.load(open(sys.argv[1])))))' "$(find "$work/r" -name report.json | head -n 1)" 2>/dev/null || true)
    for cmd in "$printed" "$in_report"; do
      [ -n "$cmd" ] || continue
      case "$cmd" in "phong explain "*) ;; *) fail "not a phong explain command: $cmd" ;; esac
      (cd "$src" && eval "\"\$phong\" ${cmd#phong }") > "$work/ex" 2> "$work/err" || fail "'$cmd' failed: $(cat "$work/err")"
      grep -qF "pixel (3, 2) of" "$work/ex" || fail "'$cmd' does not explain pixel (3, 2): $(head -3 "$work/ex")"
    done
    [ -n "$in_report" ] || echo "note: no explain command in report.json"
    ;;
  version_names_revision_and_openimageio)
    # phong X.Y.Z as CMake's project(); a revision git knows (12 hex digits, "-dirty" if built
    # with changes) or "unknown"; OpenImageIO's version as the loaded library reports it, the
    # one pkg-config (the build's) names, and where the module was loaded from.
    "$phong" --version > "$work/out" 2> "$work/err" || fail "exit $?: $(cat "$work/err")"
    [ -s "$work/err" ] && fail "stderr: $(cat "$work/err")"
    version=$(sed -n 's/^project(phong VERSION \([0-9.]*\) .*/\1/p' "$src/CMakeLists.txt")
    [ "$(sed -n 1p "$work/out")" = "phong $version" ] || fail "line 1: $(sed -n 1p "$work/out"), expected phong $version"
    revision=$(sed -n 's/^git revision //p' "$work/out")
    if git -C "$src" rev-parse HEAD > /dev/null 2>&1; then
      [[ $revision =~ ^[0-9a-f]{12}(-dirty)?$ ]] || fail "revision: '$revision'"
      git -C "$src" cat-file -e "${revision%-dirty}^{commit}" || fail "git does not know revision $revision"
    else
      [ "$revision" = unknown ] || fail "revision outside git: '$revision'"
    fi
    oiio=$(pkg-config --modversion OpenImageIO)
    module=$(dirname "$(readlink -f "$phong")")/libphong-oiio.so
    grep -qxF "OpenImageIO ${oiio%.*} (loaded from $module, built against $oiio)" "$work/out" ||
      fail "OpenImageIO line: $(sed -n 3p "$work/out"), expected OpenImageIO ${oiio%.*} … $module … $oiio"
    # Without its module: says so, still exit 0.
    cp "$phong" "$work/phong"
    "$work/phong" --version > "$work/out" || fail "without the module: exit $?"
    grep -qF "OpenImageIO not loaded (built against $oiio): $work/libphong-oiio.so: error: cannot load the image library" "$work/out" ||
      fail "without the module: $(cat "$work/out")"
    ;;
  git_revision_is_taken_at_build_time)
    # cmake/git_revision.cmake: the checkout's HEAD, "-dirty" with a changed tracked file,
    # "unknown" outside git; the file is not rewritten when nothing changed.
    command -v git > /dev/null || { echo "SKIP: git is needed"; exit 77; }
    gen() { cmake -DSOURCE_DIR="$1" -DOUTPUT="$work/info.cpp" -DVERSION=9.8.7 -DOIIO_VERSION=1.2.3.4 -DGIT="$(command -v git)" \
              -P "$src/cmake/git_revision.cmake" || fail "cmake -P failed"; sed -n 's/.*kGitRevision = "\(.*\)";/\1/p' "$work/info.cpp"; }
    mkdir "$work/plain"
    [ "$(gen "$work/plain")" = unknown ] || fail "outside git: $(cat "$work/info.cpp")"
    grep -qF 'kPhongVersion = "9.8.7"' "$work/info.cpp" && grep -qF 'kOpenImageIOBuildVersion = "1.2.3.4"' "$work/info.cpp" ||
      fail "version lines: $(cat "$work/info.cpp")"
    mkdir "$work/repo" && cd "$work/repo" && git init -q && echo a > f && git add f &&
      git -c user.name=t -c user.email=t@t commit -qm one || fail "git repo"
    head=$(git rev-parse --short=12 HEAD)
    [ "$(gen "$work/repo")" = "$head" ] || fail "clean: $(cat "$work/info.cpp"), expected $head"
    touch -d '2000-01-01' "$work/info.cpp"
    gen "$work/repo" > /dev/null
    [ "$(stat -c %Y "$work/info.cpp")" = "$(date -d '2000-01-01' +%s)" ] || fail "rewritten although unchanged"
    echo b > f
    [ "$(gen "$work/repo")" = "$head-dirty" ] || fail "dirty: $(cat "$work/info.cpp")"
    # A folder inside a checkout but not its top is not that checkout's source: unknown.
    mkdir "$work/repo/sub"
    [ "$(gen "$work/repo/sub")" = unknown ] || fail "a subfolder of another checkout: $(cat "$work/info.cpp")"
    ;;
  misuse_exits_1_with_the_usage_line)
    # Every command-line misuse: the error and the command's usage line on stderr, nothing on
    # stdout, exit status 1 (CLI11's own codes were 105–109); --help: stdout, exit 0.
    scene="$src/scenes/01-ambient.json"
    expect_misuse() {  # MESSAGE USAGE ARGS...
      local message=$1 usage=$2; shift 2
      "$phong" "$@" > "$work/out" 2> "$work/err"
      local code=$?
      [ $code -eq 1 ] || fail "phong $*: exit $code, expected 1: $(cat "$work/err")"
      grep -qF -- "$message" "$work/err" || fail "phong $*: message: $(cat "$work/err")"
      grep -qF -- "Usage: $usage" "$work/err" || fail "phong $*: no usage line 'Usage: $usage': $(cat "$work/err")"
      [ -s "$work/out" ] && fail "phong $*: stdout: $(cat "$work/out")"
      return 0
    }
    expect_misuse 'phong: error: unknown command "rendr"; did you mean "render"?' \
      "phong [--version] {render,export-pov,validate,explain,compare,import,merge} ..." rendr "$scene" -o "$work/x.png"
    expect_misuse 'phong: error: unknown command "exlpain"; did you mean "explain"?' "phong " exlpain "$scene" 0 0
    expect_misuse 'phong: error: unknown command "frobnicate"; the commands are render, export-pov, validate, explain, compare, import or merge' \
      "phong " frobnicate
    expect_misuse "phong: error: a command is required: render, export-pov, validate, explain, compare, import or merge" "phong "
    expect_misuse "phong render: error: The following argument was not expected: --bogus" \
      "phong render SCENES... -o OUTPUT [--width WIDTH]" render "$scene" -o "$work/x.png" --bogus
    expect_misuse "phong render: error: --output is required" "phong render SCENES..." render "$scene"
    expect_misuse "phong render: error: --output: 1 required TEXT missing" "phong render " render "$scene" -o
    expect_misuse "phong render: error: --bits: 7 not in {8,16,32}" "phong render " render "$scene" -o "$work/x.png" --bits 7
    expect_misuse "phong render: error: --width: Value 0 not in range 1 to 16384" "phong render " render "$scene" -o "$work/x.png" --width 0
    expect_misuse "phong render: error: --width: must be a whole number, got ten" "phong render " render "$scene" -o "$work/x.png" --width ten
    # Not a whole number is not "out of range" (CLI11's Range said "Value 2.5 not in range 1 to 64").
    expect_misuse "phong render: error: --samples: must be a whole number, got 2.5" "phong render " render "$scene" -o "$work/x.png" --samples 2.5
    expect_misuse "phong render: error: --threads: must be a whole number, got 1.5" "phong render " render "$scene" -o "$work/x.png" --threads 1.5
    expect_misuse "phong compare: error: --samples: must be a whole number, got 2.5" "phong compare " compare "$scene" "$work/x.png" --samples 2.5
    expect_misuse "phong validate: error: --jobs: must be a whole number, got 0.5" "phong validate " validate "$scene" --jobs 0.5
    expect_misuse "phong explain: error: --height: must be a whole number, got 2.5" "phong explain " explain "$scene" 0 0 --height 2.5
    expect_misuse "phong explain: error: The following argument was not expected: 3" "phong explain SCENE X Y" explain "$scene" 1 2 3
    # Whole numbers as written, in decimal: CLI11 alone read 010 as octal 8 (explaining pixel 8)
    # and 0x10 as 16; the argument is named as the usage line shows it.
    expect_misuse "phong explain: error: X: must be a whole number without leading zeros (which would read it as octal), got 010" \
      "phong explain SCENE X Y" explain "$scene" 010 5
    expect_misuse "phong explain: error: Y: must be a whole number, got 0x10" "phong explain SCENE X Y" explain "$scene" 5 0x10
    expect_misuse "phong explain: error: X: must be a whole number, got 1e3" "phong explain SCENE X Y" explain "$scene" 1e3 5
    expect_misuse "phong explain: error: --sample: must be a whole number without leading zeros (which would read it as octal), got 01" \
      "phong explain " explain "$scene" 0 0 --sample 01
    expect_misuse "phong render: error: --bits: must be a whole number without leading zeros (which would read it as octal), got 010" \
      "phong render " render "$scene" -o "$work/x.png" --bits 010
    expect_misuse "phong render: error: --width: must be a whole number without leading zeros (which would read it as octal), got 0640" \
      "phong render " render "$scene" -o "$work/x.png" --width 0640
    expect_misuse "phong merge: error: --bits: must be a whole number, got 0x10" "phong merge " merge "$work/a.exr" -o "$work/b.exr" --bits 0x10
    expect_misuse "phong compare: error: SCENE is required" "phong compare SCENE IMAGE" compare
    # A missing argument is named as the usage line shows it (CLI11 said "scenes is required").
    expect_misuse "phong render: error: SCENES is required" "phong render SCENES..." render -o "$work/x.png"
    expect_misuse "phong validate: error: SCENES is required" "phong validate SCENES..." validate
    expect_misuse "phong explain: error: Y is required" "phong explain SCENE X Y" explain "$scene" 1
    expect_misuse "phong merge: error: TILES is required" "phong merge TILES..." merge -o "$work/x.exr"
    expect_misuse "phong validate: error: The following argument was not expected: --bogus" "phong validate SCENES..." validate "$scene" --bogus
    expect_misuse "phong export-pov: error: --output is required" "phong export-pov SCENE -o OUTPUT" export-pov "$scene"
    expect_misuse "phong merge: error: --output is required" "phong merge TILES... -o OUTPUT" merge "$work/a.exr"
    expect_misuse "phong render: error: --progress: loud not in {auto,bar,json,none}" "phong render " render "$scene" -o "$work/x.png" --progress loud
    # Values of a form of their own (they were bad-input errors without the prefix or the usage
    # line): refused before any scene is loaded.
    expect_misuse "phong render: error: --size: 8by8 is not WIDTHxHEIGHT, e.g. 1920x1080 (sides 1…16384)" "phong render " \
      render "$scene" -o "$work/{width}.png" --size 8x8 --size 8by8
    expect_misuse "phong render: error: --size: 20000x10 is not WIDTHxHEIGHT" "phong render " render "$scene" -o "$work/x.png" --size 20000x10
    expect_misuse "phong render: error: --crop: 1,2,3 is not X0,Y0,X1,Y1: the pixels X0 ≤ x < X1, Y0 ≤ y < Y1, e.g. 0,0,960,540" \
      "phong render " render "$scene" -o "$work/x.png" --crop 1,2,3
    expect_misuse "phong render: error: --shard: 2/2 is not I/N with 0 ≤ I < N, e.g. 0/4 … 3/4" "phong render " \
      render "$scene" -o "$work/x.png" --shard 2/2
    expect_misuse "phong render: error: --shard: 1 is not I/N" "phong render " render "$scene" -o "$work/x.png" --shard 1
    [ "$(ls -A "$work" | grep -v -E '^(out|err)$')" = "" ] || fail "files written: $(ls -A "$work")"
    for args in "--help" "render --help" "compare --help"; do
      "$phong" $args > "$work/out" 2> "$work/err" || fail "phong $args: exit $?"
      grep -q "^Usage: phong" "$work/out" || fail "phong $args: no usage on stdout: $(head -3 "$work/out")"
      [ -s "$work/err" ] && fail "phong $args: stderr: $(cat "$work/err")"
    done
    grep -qF -- "[--compression {none,rle,zips,zip,piz,pxr24,b44,b44a,dwaa,dwab}]" <("$phong" render --help) ||
      fail "render --help's usage line lacks --compression's choices"
    ;;
  renders_are_byte_for_byte_reproducible)
    # The same scene rendered twice, more than a second apart, gives the same bytes in EXR
    # (with every layer, each compression), PNG, TIFF and SGI: no time stamp (OpenImageIO
    # would write one, in seconds, into EXR and TIFF: then the hashes differ), no other stamp,
    # no uninitialised header bytes (OpenImageIO's SGI writer leaves its image name so).
    scene="$src/scenes/showcase.json"
    render_all() {  # DIR
      mkdir "$1"
      "$phong" render "$scene" -o "$1/a.png" --size 64x40 || fail "png"
      "$phong" render "$scene" -o "$1/a.tif" --size 64x40 || fail "tif"
      "$phong" render "$scene" -o "$1/a.sgi" --size 64x40 || fail "sgi"
      "$phong" render "$scene" -o "$1/a.exr" --size 64x40 --layers || fail "exr"
      "$phong" render "$scene" -o "$1/a16.exr" --size 64x40 --bits 16 --compression zip || fail "exr zip"
      "$phong" render "$scene" -o "$1/piz.exr" --size 64x40 --layers --compression piz || fail "exr piz"
      "$phong" render "$scene" -o "$1/dwaa.exr" --size 64x40 --compression dwaa || fail "exr dwaa"
    }
    render_all "$work/1"
    sleep 1.1
    render_all "$work/2"
    for f in a.png a.tif a.sgi a.exr a16.exr piz.exr dwaa.exr; do
      [ "$(sha256sum < "$work/1/$f")" = "$(sha256sum < "$work/2/$f")" ] ||
        fail "$f differs between two renders: $(cmp "$work/1/$f" "$work/2/$f" | head -1)"
      if command -v oiiotool > /dev/null; then
        oiiotool --info -v "$work/1/$f" > "$work/info" 2>&1 || fail "oiiotool $f"
        grep -qi "DateTime\|capDate\|HostComputer" "$work/info" && fail "$f has a stamp: $(grep -i "DateTime\|capDate\|Host" "$work/info")"
      fi
    done
    true
    ;;
  exr_compression_option)
    # --compression picks OpenEXR's compression: written into the header, lossless ones give
    # the same pixels; only for .exr; an unknown one is misuse (exit 1 with the usage line).
    command -v oiiotool > /dev/null || { echo "SKIP: oiiotool is needed"; exit 77; }
    scene="$src/scenes/05-all-terms.json"
    "$phong" render "$scene" -o "$work/default.exr" --size 48x36 --layers || fail "default"
    oiiotool --info -v "$work/default.exr" | grep -q 'compression: "none"' || fail "the default is not none: $(oiiotool --info -v "$work/default.exr")"
    for c in none rle zips zip piz pxr24 b44 b44a dwaa dwab; do
      "$phong" render "$scene" -o "$work/$c.exr" --size 48x36 --layers --compression $c || fail "$c: exit $?"
      oiiotool --info -v "$work/$c.exr" | grep -q "compression: \"$c\"" || fail "$c: $(oiiotool --info -v "$work/$c.exr" | grep compression)"
    done
    for c in rle zips zip piz; do
      idiff -fail 0 -warn 0 "$work/none.exr" "$work/$c.exr" > /dev/null || fail "$c is not lossless: $(idiff "$work/none.exr" "$work/$c.exr")"
    done
    "$phong" render "$scene" -o "$work/a.png" --size 8x6 --compression zip 2> "$work/err" && fail "png with --compression: exit 0"
    grep -qF 'a.png: error: --compression applies to OpenEXR output (.exr) only, got ".png"' "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$scene" -o "$work/b.exr" --size 8x6 --compression lzw 2> "$work/err"
    [ $? -eq 1 ] || fail "an unknown compression: exit code"
    grep -qF -- "phong render: error: --compression: lzw not in {none,rle,zips,zip,piz,pxr24,b44,b44a,dwaa,dwab}" "$work/err" ||
      fail "message: $(cat "$work/err")"
    grep -qF "Usage: phong render" "$work/err" || fail "no usage line: $(cat "$work/err")"
    [ -e "$work/a.png" ] || [ -e "$work/b.exr" ] && fail "files written on error"
    true
    ;;
  stats_json_has_the_stats_figures)
    # --stats --json: one JSON object per image on stderr (one line), the same figures as the
    # text --stats; a batch closes with its summary object; --json needs --stats.
    scene="$src/scenes/showcase.json"
    "$phong" render "$scene" -o "$work/a.png" --size 64x40 --stats 2> "$work/text" || fail "text: exit $?"
    "$phong" render "$scene" -o "$work/a.png" --size 64x40 --stats --json 2> "$work/json" > "$work/out" || fail "json: exit $?"
    [ -s "$work/out" ] && fail "stdout: $(cat "$work/out")"
    [ "$(wc -l < "$work/json")" -eq 1 ] || fail "not one line: $(cat "$work/json")"
    python3 - "$work/json" "$work/text" "$work/a.png" "$scene" <<'PY' || fail "JSON: $(cat "$work/json") / text: $(cat "$work/text")"
import json, re, sys
j = json.load(open(sys.argv[1]))
text = open(sys.argv[2]).read()
m = re.search(r"phong: (.*): (\d+)x(\d+), (\d+)×\d+ samples, (\d+) triangles, (\d+) BVH nodes \(([\d.]+) MiB\), (\d+) lights \((\d+) in the light BVH, (\d+) with light buffers of ([\d.]+) MiB\), shading: specular (on|off), attenuation (on|off), shadows (on|off); traversal: ray packets (on|off), shadow packets (on|off), AVX2 (on|off), triangle lanes (on|off), shading lanes (on|off)", text)
assert m, text
assert j["output"] == sys.argv[3] == m.group(1), j["output"]
assert j["scene"] == sys.argv[4], j["scene"]
assert (j["width"], j["height"], j["samples_per_side"]) == (64, 40, int(m.group(4))) == (int(m.group(2)), int(m.group(3)), int(m.group(4)))
assert j["triangles"] == int(m.group(5)) and j["triangles"] > 0, j["triangles"]  # the showcase's torus mesh
assert j["bvh_nodes"] == int(m.group(6)) and abs(j["bvh_bytes"] / 2**20 - float(m.group(7))) <= 0.05
assert (j["lights"], j["lights_in_light_bvh"]) == (int(m.group(8)), int(m.group(9)))
assert j["light_buffers"] == int(m.group(10)) and abs(j["light_buffer_bytes"] / 2**20 - float(m.group(11))) <= 0.05
assert 0 < j["light_buffers"] <= j["lights"], j  # the showcase's point lights cast shadows over many objects
assert [j["specular"], j["attenuation"], j["shadows"]] == [g == "on" for g in m.groups()[11:14]]
assert [j["ray_packets"], j["shadow_packets"], j["avx2"], j["triangle_lanes"], j["shading_lanes"]] == [
    g == "on" for g in m.groups()[14:19]]
# The showcase's camera rays go in packets; its BVH holds spheres beside a torus mesh, so neither
# shadow packets nor triangle lanes; AVX2 as the CPU's own flags tell, and with it the shading in
# lanes.
assert j["ray_packets"] and not j["shadow_packets"] and not j["triangle_lanes"], j
avx2 = " avx2 " in open("/proc/cpuinfo").read().replace("\n", " ").replace("\t", " ")
assert j["avx2"] == avx2, (j, avx2)
assert j["shading_lanes"] == avx2, j
parts = ["load_s", "build_s", "trace_s", "write_s"]
assert all(isinstance(j[k], float) and j[k] >= 0 for k in parts + ["total_s", "image_library_wait_s"]), j
assert abs(j["total_s"] - sum(j[k] for k in parts)) < 1e-9, j
PY
    "$phong" render "$scene" "$src/scenes/01-ambient.json" -o "$work/{scene}.png" --size 16x12 --stats --json 2> "$work/batch" ||
      fail "batch: exit $?"
    python3 -c '
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 3 and [l["width"] for l in lines[:2]] == [16, 16], lines
assert lines[2]["images_written"] == 2 and lines[2]["failed"] == 0 and lines[2]["total_s"] > 0, lines[2]
assert abs(lines[2]["per_image_s"] - lines[2]["total_s"] / 2) < 1e-9, lines[2]
' "$work/batch" || fail "batch: $(cat "$work/batch")"
    # No image written: no time per image (null), and the text line says none.
    printf '{ "format": "phong-scene", "version": 2 }' > "$work/bad.json"
    "$phong" render "$work/bad.json" "$work/bad.json" -o "$work/{scene}.png" --stats --json 2> "$work/none"
    [ $? -eq 1 ] || fail "batch of bad scenes: exit code"
    python3 -c '
import json, sys
last = json.loads(open(sys.argv[1]).read().splitlines()[-1])
assert last["images_written"] == 0 and last["failed"] == 2 and last["per_image_s"] is None, last
' "$work/none" || fail "none written: $(cat "$work/none")"
    "$phong" render "$work/bad.json" "$work/bad.json" -o "$work/{scene}.png" --stats 2> "$work/none"
    tail -n 1 "$work/none" | grep -qE "^phong: 0 images written, 2 failed, [0-9.]+ s in all$" ||
      fail "none written: $(cat "$work/none")"
    "$phong" render "$scene" -o "$work/b.png" --json 2> "$work/err"
    [ $? -eq 1 ] || fail "--json without --stats: exit code"
    grep -qF -- "--json requires --stats" "$work/err" || fail "message: $(cat "$work/err")"
    ;;
  scene_from_stdin_and_image_to_stdout)
    # `-` as the scene reads standard input (relative mesh paths from the current directory);
    # `-o - --format F` writes the image to standard output: both byte for byte the files'.
    cd "$src/scenes" || fail "cd"
    "$phong" render showcase.json -o "$work/file.png" --size 64x40 || fail "file render"
    "$phong" render - -o "$work/stdin.png" --size 64x40 < showcase.json || fail "stdin render: exit $?"
    cmp "$work/file.png" "$work/stdin.png" || fail "the scene from stdin gives another image"
    cat showcase.json | "$phong" render - -o "$work/pipe.png" --size 64x40 || fail "piped render: exit $?"
    cmp "$work/file.png" "$work/pipe.png" || fail "the piped scene gives another image"
    for f in png exr tif sgi; do  # in memory (PNG, EXR), through a temporary file (TIFF, SGI)
      extra=""; [ $f = exr ] && extra="--layers --compression zip"
      "$phong" render showcase.json -o "$work/file.$f" --size 64x40 $extra || fail "file $f"
      "$phong" render showcase.json -o - --format $f --size 64x40 $extra > "$work/stdout.$f" || fail "stdout $f: exit $?"
      cmp "$work/file.$f" "$work/stdout.$f" || fail "$f on stdout differs from the file"
    done
    "$phong" render - -o - --format png --size 64x40 < showcase.json > "$work/both.png" || fail "stdin to stdout"
    cmp "$work/file.png" "$work/both.png" || fail "stdin to stdout differs"
    # Relative mesh paths of a scene on stdin are relative to the current directory.
    cd "$work" || fail "cd"
    "$phong" render - -o "$work/x.png" --size 8x6 < "$src/scenes/showcase.json" 2> "$work/err" && fail "mesh found from $work"
    grep -q "^<stdin>#/objects/[0-9]*/file: error: .*models/torus.obj" "$work/err" || fail "message: $(cat "$work/err")"
    printf '{ "format": ' | "$phong" render - -o "$work/x.png" 2> "$work/err" && fail "bad stdin: exit 0"
    grep -q "^<stdin>:1:13: error: syntax error" "$work/err" || fail "message: $(cat "$work/err")"
    # What cannot be done, refused before anything is written.
    "$phong" render "$src/scenes/01-ambient.json" -o - > "$work/o" 2> "$work/err" && fail "-o - without --format: exit 0"
    grep -qF -- "-o -: error: standard output has no file name to take the format from: add --format png" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$src/scenes/01-ambient.json" -o "$work/y.png" --format png 2> "$work/err" && fail "--format with a file: exit 0"
    grep -qF -- "--format png: error: applies to -o - only" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render - - -o "$work/{scene}.png" < /dev/null 2> "$work/err" && fail "- twice: exit 0"
    grep -qF -- "-: error: standard input can be read once" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$src/scenes/01-ambient.json" "$src/scenes/02-diffuse.json" -o - --format png > "$work/o" 2> "$work/err" && fail "two images to stdout: exit 0"
    grep -qF "error: 2 scenes would all be written to one file" "$work/err" || fail "message: $(cat "$work/err")"
    "$phong" render "$src/scenes/01-ambient.json" -o - --format nosuch --size 8x6 > "$work/o" 2> "$work/err" && fail "--format nosuch: exit 0"
    grep -qF 'standard output: error: no image format for extension ".nosuch"' "$work/err" || fail "message: $(cat "$work/err")"
    [ -s "$work/o" ] && fail "bytes on stdout after a refusal"
    if command -v script > /dev/null; then
      script -qec "'$phong' render '$src/scenes/01-ambient.json' -o - --format png --size 8x6" /dev/null > "$work/tty" 2>&1 &&
        fail "an image to a terminal: exit 0"
      grep -qF "standard output is a terminal: redirect it" "$work/tty" || fail "terminal: $(cat -v "$work/tty" | head -3)"
      script -qec "'$phong' render - -o '$work/t.png'" /dev/null > "$work/tty" 2>&1 && fail "a scene from a terminal: exit 0"
      grep -qF "standard input is a terminal: pipe or redirect a scene into it" "$work/tty" || fail "terminal: $(cat -v "$work/tty" | head -3)"
    fi
    [ "$(ls -A "$work" | grep -v -E '^(file|stdin|pipe|stdout|both)\.|^(err|o|tty)$')" = "" ] || fail "stray files: $(ls -A "$work")"
    ;;
  validate_refuses_scenes_that_share_a_report_folder)
    # A scene's report folder takes its file name without the extension, so a.json of two
    # folders would write one (one PASS, one false FAIL, one row in index.md): refused before any
    # scene is loaded, both files named, exit 2 (could not be validated); one file given twice
    # likewise. POV-Ray (a stand-in that records being started) never runs; nothing is written.
    mkdir -p "$work/b1" "$work/b2"
    cp "$src/scenes/02-diffuse.json" "$work/b1/a.json"
    cp "$src/scenes/04-specular.json" "$work/b2/a.json"
    printf '#!/bin/sh\ntouch "%s/povray-ran"\nexit 1\n' "$work" > "$work/povray"
    chmod +x "$work/povray"
    PHONG_POVRAY="$work/povray" "$phong" validate "$work/b1/a.json" "$work/b2/a.json" --width 16 --height 12 \
      --report "$work/rr" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 2 ] || fail "exit $code, expected 2: $(cat "$work/out" "$work/err")"
    grep -qF "$work/b2/a.json: error: its report folder $work/rr/a is already written by this run from $work/b1/a.json (a scene's report folder takes its file name without the extension): rename one of them, or validate them in runs with different --report folders" "$work/err" ||
      fail "message: $(cat "$work/err")"
    PHONG_POVRAY="$work/povray" "$phong" validate "$work/b1/a.json" "$work/b2/../b1/a.json" --width 16 --height 12 \
      --report "$work/rr" > "$work/out2" 2> "$work/err"
    code=$?
    [ $code -eq 2 ] || fail "twice: exit $code, expected 2: $(cat "$work/out2" "$work/err")"
    grep -qF "$work/b2/../b1/a.json: error: is given twice (also as $work/b1/a.json), and both would write the report folder $work/rr/a: give each scene once" "$work/err" ||
      fail "twice: message: $(cat "$work/err")"
    [ -s "$work/out" ] || [ -s "$work/out2" ] && fail "stdout: $(cat "$work/out" "$work/out2")"
    [ -e "$work/rr" ] && fail "the report folder was made: $(ls -R "$work/rr")"
    [ -e "$work/povray-ran" ] && fail "POV-Ray ran"
    ;;
  validate_threads_are_range_checked)
    # As render's and compare's: [0, 1024] (a negative count was taken silently, 100000 made
    # 32055 threads). A value outside is command-line misuse (exit 1, the usage line), and
    # nothing is validated.
    for threads in -5 100000; do
      "$phong" validate "$src/scenes/01-ambient.json" --threads $threads --width 16 --height 12 --report "$work/r" \
        > "$work/out" 2> "$work/err"
      code=$?
      [ $code -eq 1 ] || fail "--threads $threads: exit $code, expected 1: $(cat "$work/out" "$work/err")"
      grep -qF -- "phong validate: error: --threads: Value $threads not in range 0 to 1024" "$work/err" ||
        fail "--threads $threads: message: $(cat "$work/err")"
      grep -qF "Usage: phong validate SCENES..." "$work/err" || fail "--threads $threads: no usage line: $(cat "$work/err")"
      [ -e "$work/r" ] && fail "--threads $threads: validated anyway"
    done
    "$phong" validate --help | grep -qF -- "--threads INT:INT in [0 - 1024]" || fail "help: $("$phong" validate --help | grep -F -- --threads)"
    ;;
  report_folder_is_checked_before_the_work)
    # compare and validate check their report folder before loading a scene: it may not exist
    # yet (every missing folder is made, from the nearest that exists), but a file in its place,
    # or above it, is refused at once (compare: exit 4, nothing compared or printed on stdout;
    # validate: exit 2, POV-Ray never started), and so is a file where a scene's own folder in it
    # would be. Before, compare printed its whole result and PASS, then failed.
    scene="$src/scenes/02-diffuse.json"
    "$phong" render "$scene" -o "$work/a.png" --size 64x48 || fail "render"
    touch "$work/rep"
    "$phong" compare "$scene" "$work/a.png" --report "$work/rep" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 4 ] || fail "compare, a file: exit $code, expected 4: $(cat "$work/out" "$work/err")"
    grep -qxF "$work/rep: error: cannot write the report into it: it is not a folder (move it away, or give --report another folder)" "$work/err" ||
      fail "compare, a file: message: $(cat "$work/err")"
    [ -s "$work/out" ] && fail "compare, a file: compared anyway: $(cat "$work/out")"
    "$phong" compare "$scene" "$work/a.png" --report "$work/rep/sub" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 4 ] || fail "compare, below a file: exit $code, expected 4: $(cat "$work/out" "$work/err")"
    grep -qxF "$work/rep/sub: error: cannot make the report folder: $work/rep is not a folder" "$work/err" ||
      fail "compare, below a file: message: $(cat "$work/err")"
    [ -s "$work/out" ] && fail "compare, below a file: compared anyway: $(cat "$work/out")"
    "$phong" compare "$scene" "$work/a.png" --report "$work/new/deeper" > "$work/out" 2> "$work/err" ||
      fail "compare, a folder to make: exit $?: $(cat "$work/err")"
    [ -f "$work/new/deeper/report.json" ] || fail "compare, a folder to make: no report: $(ls -R "$work/new")"
    printf '#!/bin/sh\ntouch "%s/povray-ran"\nexit 1\n' "$work" > "$work/povray"
    chmod +x "$work/povray"
    cp "$scene" "$work/s.json"
    PHONG_POVRAY="$work/povray" "$phong" validate "$work/s.json" --report "$work/s.json" --width 16 --height 12 \
      > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 2 ] || fail "validate, the scene as the folder: exit $code, expected 2: $(cat "$work/out" "$work/err")"
    grep -qxF "$work/s.json: error: cannot write the report into it: it is not a folder (move it away, or give --report another folder)" "$work/err" ||
      fail "validate, the scene as the folder: message: $(cat "$work/err")"
    cmp -s "$scene" "$work/s.json" || fail "the scene was changed"
    mkdir "$work/rr"
    touch "$work/rr/s"
    PHONG_POVRAY="$work/povray" "$phong" validate "$work/s.json" --report "$work/rr" --width 16 --height 12 \
      > "$work/out2" 2> "$work/err"
    code=$?
    [ $code -eq 2 ] || fail "validate, a file for the scene's folder: exit $code, expected 2: $(cat "$work/out2" "$work/err")"
    grep -qxF "$work/rr/s: error: cannot write the report into it: it is not a folder (move it away, or give --report another folder)" "$work/err" ||
      fail "validate, a file for the scene's folder: message: $(cat "$work/err")"
    [ -s "$work/out" ] || [ -s "$work/out2" ] && fail "validate: stdout: $(cat "$work/out" "$work/out2")"
    [ -e "$work/povray-ran" ] && fail "validate: POV-Ray ran"
    [ "$(ls -A "$work/rr")" = s ] || fail "validate: files written: $(ls -A "$work/rr")"
    ;;
  compare_report_never_replaces_its_inputs)
    # compare --report DIR with the image under test (or the scene) in DIR would replace it
    # with the report's image.png (report.json): refused before the comparison, exit 4, the
    # input untouched and nothing written. Links count, as for render's outputs (same_file): DIR
    # through a symbolic link, the image through one, and a link in DIR to the image.
    scene="$src/scenes/02-diffuse.json"
    mkdir "$work/crep"
    "$phong" render "$scene" -o "$work/crep/image.png" --bits 16 --size 64x48 || fail "render"
    "$phong" render "$scene" -o "$work/b.png" --size 64x48 || fail "render b"
    before=$(md5sum < "$work/crep/image.png")
    ln -s crep "$work/link"
    ln -s crep/image.png "$work/i.png"
    mkdir "$work/other"
    ln -s ../crep/image.png "$work/other/image.png"
    for args in "$work/crep/image.png --report $work/crep" "$work/crep/image.png --report $work/link" \
                "$work/i.png --report $work/crep/" "$work/crep/image.png --report $work/other"; do
      set -- $args
      "$phong" compare "$scene" "$@" > "$work/out" 2> "$work/err"
      code=$?
      [ $code -eq 4 ] || fail "$args: exit $code, expected 4: $(cat "$work/out" "$work/err")"
      grep -qxF "$1: error: is the image under test, and the report would replace it with its image.png in $3: give --report another folder" "$work/err" ||
        fail "$args: message: $(cat "$work/err")"
      [ -s "$work/out" ] && fail "$args: compared anyway: $(cat "$work/out")"
    done
    cp "$scene" "$work/crep/report.json"
    "$phong" compare "$work/crep/report.json" "$work/b.png" --report "$work/crep" > "$work/out" 2> "$work/err"
    code=$?
    [ $code -eq 4 ] || fail "the scene: exit $code, expected 4: $(cat "$work/out" "$work/err")"
    grep -qxF "$work/crep/report.json: error: is the scene, and the report would replace it with its report.json in $work/crep: give --report another folder" "$work/err" ||
      fail "the scene: message: $(cat "$work/err")"
    cmp -s "$scene" "$work/crep/report.json" || fail "the scene was changed"
    [ "$(md5sum < "$work/crep/image.png")" = "$before" ] || fail "the image under test was replaced"
    [ "$(ls -A "$work/crep" | tr '\n' ' ')" = "image.png report.json " ] || fail "files written: $(ls -A "$work/crep")"
    # Elsewhere, the report is written and the image is still the one tested.
    "$phong" compare "$scene" "$work/crep/image.png" --report "$work/r" > "$work/out" 2> "$work/err" ||
      fail "another folder: exit $?: $(cat "$work/out" "$work/err")"
    [ -f "$work/r/image.png" ] || fail "another folder: no image.png"
    [ "$(md5sum < "$work/crep/image.png")" = "$before" ] || fail "the image under test was replaced"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "PASS $case"
