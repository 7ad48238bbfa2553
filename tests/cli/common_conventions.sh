#!/usr/bin/env bash
# The command-line conventions every tool shares (DESIGN.md §11, cli/common),
# exercised through the oct-selftest-cli fixture: exit codes, --help and
# --version, one-line errors naming the tool, atomic outputs, '-' streams.
# Usage: bash tests/cli/common_conventions.sh BIN_DIR   (from the project root)
set -euo pipefail

BIN=${1:?usage: common_conventions.sh BIN_DIR}
TOOL="$BIN/oct-selftest-cli"
NAME=oct-selftest-cli
VERSION=$(sed -n 's/^project(octex VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
OUT="$WORK/stdout" ERR="$WORK/stderr" DIR="$WORK/files"
mkdir "$DIR"

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# run ARGS...: runs the tool, stdout to $OUT and stderr to $ERR; sets $rc.
run() { rc=0; "$TOOL" "$@" >"$OUT" 2>"$ERR" || rc=$?; }
expect_rc() { [[ $rc == "$1" ]] || fail "$2: exit $rc, expected $1; stderr: $(cat "$ERR")"; }
# expect_error CODE WHAT PATTERN: exit CODE and exactly one stderr line,
# `NAME: error: ...` matching PATTERN.
expect_error() {
    expect_rc "$1" "$2"
    [[ $(wc -l <"$ERR") == 1 ]] || fail "$2: expected one stderr line, got: $(cat "$ERR")"
    grep -q "^$NAME: error: .*$3" "$ERR" || fail "$2: stderr does not match '$3': $(cat "$ERR")"
}
expect_quiet_stderr() { [[ ! -s $ERR ]] || fail "$1: unexpected stderr: $(cat "$ERR")"; }
# The directory holds exactly these names (no temporary left behind).
expect_files() {
    local got
    got=$(cd "$DIR" && ls -A | paste -sd ' ')
    [[ $got == "$*" ]] || fail "$DIR holds '$got', expected '$*'"
}

# Usage errors: exit 2, the error and a pointer to --help on stderr, nothing on stdout.
run --no-such-flag
expect_rc 2 "unknown flag"
[[ $(sed -n 1p "$ERR") == "$NAME: error: "*"--no-such-flag"*" (see '$NAME --help')" ]] ||
    fail "unknown flag: $(cat "$ERR")"
[[ $(wc -l <"$ERR") == 1 ]] || fail "unknown flag: wanted one line on stderr: $(cat "$ERR")"
[[ ! -s $OUT ]] || fail "unknown flag: wrote to stdout"
for args in "--threads -1" "--threads many" "-q -v" "--bytes"; do
    # shellcheck disable=SC2086  # the words are the arguments
    run $args
    expect_rc 2 "bad usage '$args'"
done

# --help and --version: exit 0, text on stdout.
run --help
expect_rc 0 "--help"
grep -q "Usage: $NAME" "$OUT" && grep -q -- "--threads" "$OUT" && grep -q "Exit status" "$OUT" ||
    fail "--help: unexpected text: $(cat "$OUT")"
expect_quiet_stderr "--help"
run --version
expect_rc 0 "--version"
grep -qx "$NAME $VERSION (liboctex $VERSION) formats: selftest 1.0" "$OUT" ||
    fail "--version: got '$(cat "$OUT")'"

# A successful write: the whole file, nothing on stderr (no progress bar off a terminal).
run --bytes 10000 -o "$DIR/a.bin"
expect_rc 0 "write a file"
expect_quiet_stderr "write a file"
[[ $(wc -c <"$DIR/a.bin") == 10000 ]] || fail "write a file: wrong size"
expect_files a.bin

# A run failing midway leaves no file and an existing output untouched.
run --bytes 100000 --fail-after 5000 -o "$DIR/new.bin"
expect_error 1 "failing run" "failing on request"
printf old >"$DIR/old.bin"
run --bytes 100000 --fail-after 5000 -o "$DIR/old.bin"
expect_error 1 "failing run over an existing file" "failing on request"
[[ $(cat "$DIR/old.bin") == old ]] || fail "failing run: the existing output was touched"
expect_files a.bin old.bin
run "$DIR/a.bin" -o "$DIR/old.bin"
expect_rc 0 "replace an existing file"
cmp -s "$DIR/a.bin" "$DIR/old.bin" || fail "replace an existing file: wrong content"
rm "$DIR/old.bin"

# '-' streams: binary output to a pipe, input from a pipe.
rc=0
"$TOOL" "$DIR/a.bin" -o - 2>"$ERR" | cat >"$WORK/piped" || rc=$?
expect_rc 0 "binary to a pipe"
cmp -s "$DIR/a.bin" "$WORK/piped" || fail "binary to a pipe: wrong bytes"
rc=0
"$TOOL" - -o "$DIR/b.bin" <"$DIR/a.bin" 2>"$ERR" || rc=$?
expect_rc 0 "binary from stdin"
cmp -s "$DIR/a.bin" "$DIR/b.bin" || fail "binary from stdin: wrong bytes"
run - - --bytes 1
expect_rc 2 "two positionals"

# System failures: exit 3 naming the file.
run "$DIR/missing.bin" -o "$DIR/c.bin"
expect_error 3 "missing input" "$DIR/missing.bin: No such file or directory"
run "$DIR" -o "$DIR/c.bin"
expect_error 3 "directory as input" "$DIR: is a directory"
run --bytes 10 -o "$DIR/no/such/dir/c.bin"
expect_error 3 "output in a missing directory" "$DIR/no/such/dir/c.bin"
expect_files a.bin b.bin
if [[ -w /dev/full ]]; then
    rc=0
    "$TOOL" --bytes 10 -o - >/dev/full 2>"$ERR" || rc=$?
    expect_error 3 "binary to a full disk" "<stdout>: write failed"
    rc=0
    "$TOOL" --bytes 10 >/dev/full 2>"$ERR" || rc=$?
    expect_error 3 "text report to a full disk" "<stdout>: write failed"
fi

# A gate: the work is done (the output committed), exit 4.
run --bytes 100 --max-bytes 10 -o "$DIR/g.bin"
expect_rc 4 "gate"
grep -q "^$NAME: gate failed: " "$ERR" || fail "gate: stderr: $(cat "$ERR")"
[[ $(wc -c <"$DIR/g.bin") == 100 ]] || fail "gate: the output was not committed"
run --bytes 100 --max-bytes 100
expect_rc 0 "gate passed"

# Exceptions become one-line internal errors.
run --throw
expect_error 1 "exception" "internal error: thrown on request"

# A value the library refuses (InvalidArgument) that a tool passed on is the
# tool's bug, not a usage error: exit 1, never 2 (which says "fix your command").
run --library-error
expect_error 1 "library InvalidArgument" "given twice"

# --json: on stdout, or on stderr when stdout carries data.
run --bytes 100 --json
expect_rc 0 "--json"
grep -q '"bytes": 100' "$OUT" || fail "--json: no report on stdout: $(cat "$OUT")"
run --bytes 100 --json -o -
expect_rc 0 "--json with -o -"
[[ $(wc -c <"$OUT") == 100 ]] || fail "--json with -o -: stdout is not only the data"
grep -q '"bytes": 100' "$ERR" || fail "--json with -o -: no report on stderr"

# -v adds info lines; -q stays silent.
run -v --bytes 100 -o "$DIR/v.bin"
grep -qx "$NAME: copied 100 bytes" "$ERR" || fail "-v: stderr: $(cat "$ERR")"
run -q --bytes 100 -o "$DIR/v.bin"
expect_quiet_stderr "-q"

# Binary data never goes to or comes from a terminal (needs a pseudo-terminal).
if script -qec true /dev/null >/dev/null 2>&1; then
    script -qec "'$TOOL' --bytes 10 -o -" /dev/null >"$OUT" 2>&1 </dev/null || true
    grep -q "refusing to write binary data to a terminal" "$OUT" ||
        fail "binary to a terminal: $(cat "$OUT")"
    script -qec "'$TOOL' - -o '$DIR/t.bin'" /dev/null >"$OUT" 2>&1 </dev/null || true
    grep -q "refusing to read binary data from a terminal" "$OUT" ||
        fail "binary from a terminal: $(cat "$OUT")"
fi

if ((failures)); then
    echo "common_conventions: $failures failure(s)" >&2
    exit 1
fi
echo "common_conventions: ok"
