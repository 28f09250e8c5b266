#!/bin/sh
# End-to-end checks of softdob_learn: a fit writes gp.yaml and summary.json (exit 0), and
# bad input exits 2 with a message naming the problem. Usage: softdob_learn_cli_test.sh BIN
set -u
BIN="$1"
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 40 rows, deterministic: y = sin(a) + b^2 / 2.
awk 'BEGIN { print "a,b,y"; for (i = 0; i < 40; i++) { a = (i % 7) / 3.0 - 1; b = (i % 5) / 2.0 - 1;
             printf "%.6f,%.6f,%.6f\n", a, b, sin(a) + b * b / 2 + 0.01 * ((i * 37) % 11 - 5) } }' > "$DIR/xy.csv"

"$BIN" --data="$DIR/xy.csv" --inputs=a,b --outputs=y --out="$DIR/out" --holdout=0.25 \
  --restarts=2 --seed=3 2> "$DIR/log" || fail "fit exited $? ($(cat "$DIR/log"))"
[ -s "$DIR/out/gp.yaml" ] || fail "no gp.yaml"
[ -s "$DIR/out/summary.json" ] || fail "no summary.json"
grep -q '"log_marginal_likelihood"' "$DIR/out/summary.json" || fail "summary lacks the LML"
grep -q '"rmse"' "$DIR/out/summary.json" || fail "summary lacks held-out error"
grep -q 'start 1/2' "$DIR/log" || fail "no progress lines on stderr"

# Same seed, same model file.
"$BIN" --data="$DIR/xy.csv" --inputs=a,b --outputs=y --out="$DIR/out2" --holdout=0.25 \
  --restarts=2 --seed=3 2> /dev/null || fail "second fit"
cmp -s "$DIR/out/gp.yaml" "$DIR/out2/gp.yaml" || fail "same seed gave a different model"

expect_bad() {  # expect_bad PATTERN ARGS...: exit code 2 and PATTERN on stderr
  pattern="$1"; shift
  "$BIN" "$@" 2> "$DIR/err" > /dev/null
  code=$?
  [ $code -eq 2 ] || fail "expected exit 2, got $code for $* ($(cat "$DIR/err"))"
  grep -q -- "$pattern" "$DIR/err" || fail "expected '$pattern' in: $(cat "$DIR/err")"
}
printf 'a,b,y\n0,1,2\n1,nan,3\n2,3,4\n' > "$DIR/nan.csv"
expect_bad "nan.csv:3" --data="$DIR/nan.csv" --inputs=a,b --outputs=y --out="$DIR/o"
printf 'a,b,y\n0,1,2\n' > "$DIR/one.csv"
expect_bad "one.csv" --data="$DIR/one.csv" --inputs=a,b --outputs=y --out="$DIR/o"
expect_bad "c" --data="$DIR/xy.csv" --inputs=a,c --outputs=y --out="$DIR/o"
expect_bad "kernel" --data="$DIR/xy.csv" --inputs=a,b --outputs=y --out="$DIR/o" --kernel=rbf
expect_bad "holdout" --data="$DIR/xy.csv" --inputs=a,b --outputs=y --out="$DIR/o" --holdout=1.5
expect_bad "data" --inputs=a,b --outputs=y --out="$DIR/o"
echo "softdob_learn CLI: all checks passed"
