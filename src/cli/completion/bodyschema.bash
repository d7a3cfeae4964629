# Bash completion for bodyschema (installed by cmake --install into
# share/bash-completion/completions). Commands and each command's options
# are read from the program's own --help, so they never go stale; after
# `simulate`, the built-in scenarios from `simulate --list`; after
# `experiment`, its robots and `merge`; else file names.
_bodyschema() {
  local cur=${COMP_WORDS[COMP_CWORD]}
  local program=${COMP_WORDS[0]}
  COMPREPLY=()
  if ((COMP_CWORD == 1)); then
    local commands
    commands=$("$program" --help 2>/dev/null |
      awk '/^Subcommands:/ {listed = 1; next} listed && NF {print $1}')
    mapfile -t COMPREPLY < <(compgen -W "$commands --help --version" -- "$cur")
    return
  fi
  local command=${COMP_WORDS[1]}
  if [[ $cur == -* ]]; then
    local options
    options=$("$program" "$command" --help 2>/dev/null |
      grep -oE '^ +(-[A-Za-z],)?--[a-z][-a-z0-9]*' | sed -E 's/^ +//; s/^-[A-Za-z],//')
    mapfile -t COMPREPLY < <(compgen -W "$options" -- "$cur")
    return
  fi
  if [[ $command == experiment && $COMP_CWORD -eq 2 ]]; then
    mapfile -t COMPREPLY < <(compgen -W "khepera quadruped all merge" -- "$cur")
    return
  fi
  if [[ $command == simulate && $COMP_CWORD -eq 2 ]]; then
    local scenarios
    scenarios=$("$program" simulate --list 2>/dev/null | awk '/^  [a-z]/ {print $1}')
    mapfile -t COMPREPLY < <(compgen -W "$scenarios" -- "$cur")
  fi
  local file
  while IFS= read -r file; do COMPREPLY+=("$file"); done < <(compgen -f -- "$cur")
}
complete -o filenames -F _bodyschema bodyschema
