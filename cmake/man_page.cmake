# Writes phong.1 with help2man (cmake -P, at build time: -DPHONG=… -DHELP2MAN=… -DVERSION=…
# -DOUTPUT=…) from the built executable's --help, with every command's usage line and help
# in a COMMANDS section, the exit statuses and the files phong uses.
include(${CMAKE_CURRENT_LIST_DIR}/help_text.cmake)

# roff: a backslash is \e; a line starting with . or ' would be a request; × is \(mu (the
# help's one character beyond ASCII).
function(roff_verbatim text out)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "×" "\\(mu" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

phong_subcommands(subs)
set(synopsis "")
set(commands "")
foreach(sub IN LISTS subs)
  phong_help(ARGS ${sub} OUT help)
  string(REGEX MATCH "Usage: [^\n]*(\n +[^\n]*)*" usage "${help}")
  string(REGEX REPLACE "^Usage: phong ${sub} ?" "" usage "${usage}")
  string(REGEX REPLACE "\n +" " " usage "${usage}")
  roff_verbatim("${usage}" usage)
  roff_verbatim("${help}" help)
  string(APPEND synopsis ".B phong ${sub}\n${usage}\n.br\n")
  string(APPEND commands ".SS ${sub}\n.nf\n${help}.fi\n")
endforeach()

set(include_file "${OUTPUT}.include")
file(WRITE "${include_file}" "[SYNOPSIS]
.B phong
[\\-\\-version] [\\-\\-help]
.br
${synopsis}
[COMMANDS]
${commands}
[EXIT STATUS]
.TP
0
success (\\-\\-help and \\-\\-version too)
.TP
1
bad input: a scene that does not load, an image that cannot be written, or command\\-line misuse
(an unknown command or option, a missing or bad value), reported with the command's usage line;
.B validate:
some scene failed;
.B compare:
a warning
.TP
2
.B validate:
some scene could not be validated;
.B compare:
a failure
.TP
3, 4
.B compare:
the image's aspect ratio is not the scene's; a file cannot be read
[FILES]
.TP
.I PREFIX/lib/phong/libphong\\-oiio.so
the image module (OpenImageIO), found relative to the executable
.TP
.I PREFIX/share/phong/phong\\-scene.schema.json
the JSON Schema of the scene format
.TP
.I PREFIX/share/doc/phong/
README, documentation and example scenes
[SEE ALSO]
.BR povray (1),
.BR oiiotool (1)
")

execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --version-string=${VERSION}
                        "--name=exact Phong-model images from JSON scenes, validated against POV-Ray 3.7"
                        --include=${include_file} --output=${OUTPUT} ${PHONG}
                RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "help2man failed (${failed})")
endif()
