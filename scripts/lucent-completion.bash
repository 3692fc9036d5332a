# bash completion for lucent: subcommands and options are read from the CLI's own
# --help, so they never go out of date; a few option values are listed here.
_lucent() {
    local cur prev words cword
    _init_completion || return
    if ((cword == 1)); then
        local subs
        subs=$(lucent --help 2>/dev/null | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1}')
        COMPREPLY=($(compgen -W "$subs --help --version" -- "$cur"))
        return
    fi
    case $prev in
        --light) COMPREPLY=($(compgen -W "front back left right top bottom front-left front-right floors ceilings walls walls-1 walls-2 roof +x -x +y -y +z -z" -- "$cur")); return ;;
        --light-space) COMPREPLY=($(compgen -W "view world" -- "$cur")); return ;;
        --color) COMPREPLY=($(compgen -W "rgb intensity height class uniform" -- "$cur")); return ;;
        --bg) COMPREPLY=($(compgen -W "black white" -- "$cur")); return ;;
        --up) COMPREPLY=($(compgen -W "auto" -- "$cur")); return ;;
    esac
    if [[ $cur == -* ]]; then
        local opts
        opts=$(lucent "${words[1]}" --help 2>/dev/null | grep -oE -- '(^|[ ,])--?[a-zA-Z][a-zA-Z0-9-]*' | tr -d ' ,' | sort -u)
        COMPREPLY=($(compgen -W "$opts" -- "$cur"))
        return
    fi
    [[ ${words[1]} == generate ]] && ((cword == 2)) && { COMPREPLY=($(compgen -W "cube building plane" -- "$cur")); return; }
    _filedir
}
complete -F _lucent lucent
