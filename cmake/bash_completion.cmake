# Writes phong's bash completion (cmake -P, at build time: -DPHONG=… -DOUTPUT=…) from the built
# executable's --help: its subcommands, each one's options, the values of options with a set
# of them (--bits 8 16 32, --compression …); files elsewhere.
include(${CMAKE_CURRENT_LIST_DIR}/help_text.cmake)
phong_subcommands(subs)
list(JOIN subs " " sub_words)
set(opt_table "")
set(valued_table "")
set(choice_table "")
foreach(sub IN LISTS subs)
  phong_options(${sub} opts valued choices)
  list(JOIN opts " " opt_words)
  list(JOIN valued " " valued_words)
  string(APPEND opt_table "    [${sub}]=\"${opt_words}\"\n")
  string(APPEND valued_table "    [${sub}]=\" ${valued_words} \"\n")
  foreach(c IN LISTS choices)
    string(REGEX MATCH "^([^=]*)=(.*)$" _ "${c}")
    string(APPEND choice_table "    [${sub} ${CMAKE_MATCH_1}]=\"${CMAKE_MATCH_2}\"\n")
  endforeach()
endforeach()

file(WRITE "${OUTPUT}" "# bash completion for phong. Generated from `phong --help` by cmake/bash_completion.cmake: do not edit.
_phong() {
  local cur=\${COMP_WORDS[COMP_CWORD]} prev=\${COMP_WORDS[COMP_CWORD-1]}
  local -A options=(
${opt_table}  )
  local -A valued=(
${valued_table}  )
  local -A choices=(
${choice_table}  )
  if [[ \$COMP_CWORD -eq 1 ]]; then
    COMPREPLY=(\$(compgen -W \"${sub_words} --help --version\" -- \"\$cur\"))
    return
  fi
  local sub=\${COMP_WORDS[1]}
  [[ -n \${options[\$sub]+set} ]] || return
  if [[ -n \${choices[\"\$sub \$prev\"]+set} ]]; then
    COMPREPLY=(\$(compgen -W \"\${choices[\"\$sub \$prev\"]}\" -- \"\$cur\"))
  elif [[ \${valued[\$sub]} == *\" \$prev \"* ]]; then
    compopt -o filenames 2>/dev/null
    COMPREPLY=(\$(compgen -f -- \"\$cur\"))
  elif [[ \$cur == -* ]]; then
    COMPREPLY=(\$(compgen -W \"\${options[\$sub]}\" -- \"\$cur\"))
  else
    compopt -o filenames 2>/dev/null
    COMPREPLY=(\$(compgen -f -- \"\$cur\"))
  fi
}
complete -F _phong phong
")
