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
grep -q 'start 1/2' "$DIR/log" || fail "no progress lines on stderr"

# The values (python3, standard library only). The noise added to y is known:
# e_i = 0.01 ((37 i) mod 11 - 5), variance ~1e-3, sd ~0.032.
#  - Held-out (10 rows): RMSE within [0.5, 2.5] x the noise sd (the noise is not
#    predictable from (a, b); a constant-mean fit would give std(y) ~ 0.5, an MSE reported
#    as RMSE 0.002); 95 % coverage of the 10 rows at least 0.7 (measured 0.9).
#  - A fit on all 40 rows (--holdout=0): its reported LML is the profiled-mean LML
#    recomputed here from its reported theta (-1/2 r^T K^-1 r - sum log L_ii - n/2 log 2 pi,
#    r = y - beta_hat, SE kernel), and theta is a maximum (+-0.05 on each log
#    hyperparameter lowers it); the noise variance is within 3x of the added noise's; the
#    predictions at the 35 grid points of the data against the noise-free sin(a) + b^2 / 2:
#    RMS error below 0.03 and max below 0.06 (measured 0.020 and 0.038), and their latent
#    variance calibrated (mean z^2 in [0.25, 4]).
awk 'BEGIN { print "a,b"; for (i = 0; i < 7; i++) for (j = 0; j < 5; j++) printf "%.6f,%.6f\n", i / 3.0 - 1, j / 2.0 - 1 }' \
  > "$DIR/grid.csv"
"$BIN" --data="$DIR/xy.csv" --inputs=a,b --outputs=y --out="$DIR/all" --holdout=0 \
  --restarts=2 --seed=3 --predict="$DIR/grid.csv" 2> /dev/null || fail "fit on all rows"
python3 - "$DIR" <<'PY' || fail "summary values (above)"
import csv, json, math, sys
d = sys.argv[1]
noise = [0.01 * ((i * 37) % 11 - 5) for i in range(40)]
noise_var = sum(e * e for e in noise) / len(noise)
sd = math.sqrt(noise_var)
errors = []
def check(ok, what):
    if not ok: errors.append(what)
h = json.load(open(d + "/out/summary.json"))["holdout"]
rmse, cov = h["rmse"][0], h["coverage95"][0]
check(0.5 * sd < rmse < 2.5 * sd, "held-out rmse %g not within [0.5, 2.5] x %g" % (rmse, sd))
check(0.7 <= cov <= 1.0, "held-out coverage95 %g" % cov)

rows = list(csv.DictReader(open(d + "/xy.csv")))
X = [(float(r["a"]), float(r["b"])) for r in rows]
y = [float(r["y"]) for r in rows]
def lml(theta):
    sf2, l1, l2, sn2 = math.exp(theta[0]), math.exp(theta[1]), math.exp(theta[2]), math.exp(theta[3])
    n = len(X)
    K = [[sf2 * math.exp(-0.5 * (((X[i][0] - X[j][0]) / l1) ** 2 + ((X[i][1] - X[j][1]) / l2) ** 2))
          + (sn2 if i == j else 0.0) for j in range(n)] for i in range(n)]
    L = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = K[i][j] - sum(L[i][k] * L[j][k] for k in range(j))
            L[i][j] = math.sqrt(s) if i == j else s / L[j][j]
    def solve_lower(b):
        x = []
        for i in range(n):
            x.append((b[i] - sum(L[i][k] * x[k] for k in range(i))) / L[i][i])
        return x
    v, w = solve_lower(y), solve_lower([1.0] * n)
    beta = sum(a * b for a, b in zip(w, v)) / sum(a * a for a in w)
    rw = [a - beta * b for a, b in zip(v, w)]
    return -0.5 * sum(a * a for a in rw) - sum(math.log(L[i][i]) for i in range(n)) - 0.5 * n * math.log(2 * math.pi)
fit = json.load(open(d + "/all/summary.json"))["fits"][0]
theta, reported = fit["theta"], fit["log_marginal_likelihood"]
best = lml(theta)
check(abs(best - reported) < 1e-8 * abs(reported), "LML %.12g, recomputed %.12g" % (reported, best))
for k in range(4):
    for step in (-0.05, 0.05):
        t = list(theta)
        t[k] += step
        check(lml(t) < best, "theta is not a maximum: theta[%d] %+g raises the LML" % (k, step))
nv = fit["noise_variance"]
check(abs(nv - math.exp(theta[3])) < 1e-12 * nv, "noise_variance is not exp(theta[3])")
check(noise_var / 3 < nv < 3 * noise_var, "noise variance %g vs the added %g" % (nv, noise_var))
grid = list(csv.DictReader(open(d + "/grid.csv")))
pred = list(csv.DictReader(open(d + "/all/predictions.csv")))
check(len(pred) == len(grid) == 35, "predictions: %d rows" % len(pred))
e = [float(p["y_mean"]) - (math.sin(float(g["a"])) + float(g["b"]) ** 2 / 2) for g, p in zip(grid, pred)]
z2 = [ei * ei / float(p["y_var"]) for ei, p in zip(e, pred)]
rms = math.sqrt(sum(x * x for x in e) / len(e))
check(rms < 0.03 and max(abs(x) for x in e) < 0.06, "prediction error rms %g max %g" % (rms, max(abs(x) for x in e)))
check(0.25 < sum(z2) / len(z2) < 4, "mean z^2 %g" % (sum(z2) / len(z2)))
for m in errors: print("  " + m)
sys.exit(1 if errors else 0)
PY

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
