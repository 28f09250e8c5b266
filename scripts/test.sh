#!/usr/bin/env bash
# The test command (CI's .ci/run calls exactly this):
#  1. installs the dependencies (Debian packages, idempotent);
#  2. builds everything (Release) and runs the whole GoogleTest suite with ctest;
#  3. installs softdob into a temporary prefix and builds a downstream project against it
#     with find_package(softdob);
#  4. runs softdob_reproduce --quick, which fails when a claim leaves its --quick pass band
#     (benchmarks/reproduce/bands.yaml), and checks that README.md's results table equals
#     the committed full run (benchmarks/reproduce/results_full.json, written with the table
#     by scripts/reproduce.sh) cell for cell and that the quick run has its claim ids;
#  5. builds the suite again with AddressSanitizer + UndefinedBehaviorSanitizer (-O1, no
#     benchmarks) into build-asan/ and runs it.
# SOFTDOB_SKIP_SANITIZERS=1 skips stage 5 and SOFTDOB_SKIP_REPRODUCE=1 stage 4 (quicker
# local runs; CI runs everything).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
asan_build="${SOFTDOB_ASAN_BUILD_DIR:-$root/build-asan}"
jobs="${SOFTDOB_JOBS:-$(nproc)}"
"$root/scripts/install_deps.sh"
start=$(date +%s)
stage() { echo "test.sh: [$(( $(date +%s) - start )) s] $*"; }

stage "Release build"
# With the Python module required: SOFTDOB_PYTHON=ON makes a missing pybind11 or NumPy a
# configuration error (CMakeLists.txt) instead of a build that silently leaves out the
# module and its pytest suite.
SOFTDOB_CMAKE_ARGS="${SOFTDOB_CMAKE_ARGS:-} -DSOFTDOB_PYTHON=ON" "$root/scripts/build.sh"
# ... and the pytest suite is registered with ctest (catches BUILD_TESTING=OFF or a lost
# registration in python/CMakeLists.txt: ctest would pass without running the suite).
python_tests="$(cd "$build" && ctest -N -R '^python_pytest$' 2>&1 || true)"
if ! grep -q '^SOFTDOB_PYTHON:BOOL=ON$' "$build/CMakeCache.txt" \
   || ! grep -q '^Total Tests: 1$' <<<"$python_tests"; then
  echo "test.sh: the Python module or its ctest python_pytest is missing from $build" \
       "(SOFTDOB_PYTHON must be ON with pybind11, NumPy and pytest; scripts/install_deps.sh" \
       "installs them)" >&2
  exit 1
fi
stage "Release build finished; running the test suite"
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 600)

stage "downstream find_package(softdob) check"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/install" > /dev/null
cmake -S "$root/examples/downstream" -B "$prefix/downstream" -DCMAKE_PREFIX_PATH="$prefix/install" \
  -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$prefix/downstream" -j "$jobs" > /dev/null
"$prefix/downstream/downstream_demo"
# The installed Python package imports from the prefix (python/CMakeLists.txt).
python_dir="$prefix/install/lib/python3/dist-packages"
PYTHONPATH="$python_dir" "$(sed -n 's/^SOFTDOB_PYTHON_EXECUTABLE:FILEPATH=//p' "$build/CMakeCache.txt")" -c "import softdob; print('installed Python module:', softdob.__file__)"

if [ "${SOFTDOB_SKIP_REPRODUCE:-0}" != 1 ]; then
  stage "softdob_reproduce --quick, and README's results table against results_full.json and this run"
  "$build/benchmarks/estimation/reproduce/softdob_reproduce" --quick --out="$prefix/reproduce" \
    > "$prefix/reproduce.log" 2>&1 || { cat "$prefix/reproduce.log"; exit 1; }
  tail -n 1 "$prefix/reproduce.log"
  python3 "$root/scripts/results_table.py" check "$root/README.md" "$root/benchmarks/reproduce/results_full.json" "$prefix/reproduce/results.json"
fi

if [ "${SOFTDOB_SKIP_SANITIZERS:-0}" != 1 ]; then
  stage "ASan + UBSan build (-O1) in $asan_build"
  mkdir -p "$asan_build"
  # The AVX2 / AVX-512 copies of learning/'s dense kernels are the generic copy's source
  # (dense_kernels.inc) compiled with other -m flags: under the sanitizers the generic copy
  # checks that source, and the two extra Eigen-heavy translation units are not built.
  # Nor are the tools that no test runs (SOFTDOB_UNTESTED_TOOLS, CMakeLists.txt): their
  # library code is compiled and run here by the tests (softdob_mujoco_twin: mujoco_twin_test).
  # The tests' own translation units get ASan but not UBSan (SOFTDOB_SANITIZE_TEST_UB,
  # CMakeLists.txt: it halves their compile time); the libraries and tools they run keep both.
  # No Python module (SOFTDOB_PYTHON=OFF): the interpreter is not instrumented, so an ASan
  # extension would need libasan preloaded into python3 and would report the interpreter's
  # own allocations as leaks; the module's C++ is the libraries', which run here.
  cmake -S "$root" -B "$asan_build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
    -DSOFTDOB_SANITIZE=ON -DBUILD_BENCHMARKS=OFF -DSOFTDOB_AVX2_KERNELS=OFF \
    -DSOFTDOB_AVX512_KERNELS=OFF -DSOFTDOB_UNTESTED_TOOLS=OFF -DSOFTDOB_SANITIZE_TEST_UB=OFF \
    -DSOFTDOB_PYTHON=OFF \
    > "$asan_build/configure.log" 2>&1 \
    || { cat "$asan_build/configure.log"; exit 1; }
  cmake --build "$asan_build" -j "$jobs"
  stage "running the test suite under ASan + UBSan"
  # Leaks are errors; any UB report stops the test (-fno-sanitize-recover in CMakeLists).
  # Five statistical / recovery tests are left to the Release stage: each repeats, at
  # Monte Carlo or long-log scale, code that shorter tests run under the sanitizers
  # (GradientCheck.FullShootingResidual and Recovery.ExactStiffnessFromNoiseFreeLog the
  # shooting residuals, Priors.UndeterminedParametersTakeTheirPriors the priors,
  # observer_test the observer), and together they took 368 s of the 489 s under ASan.
  asan_skip='Recovery\.FullDynamicsDampingWhereInertiaMatters|Recovery\.ExactStiffnessAndDampingFromModelTwo'
  asan_skip+='|Theorem3\.VarianceOfTauHat|Priors\.NoisyUnexcited|Priors\.EqualPrecision'
  # Four more, 178 of the 784 test-seconds left under ASan (CTestCostData of a clean-clone
  # rehearsal; ~390 s of wall time at -j 2), each a long run of code that a shorter test
  # still checks here:
  # - EstimateFlagsTest.LearnedObserverBeatsConstantOnItsTrainingLog (60 s: twin, then
  #   learn_psi, then estimate --observer=learned): LearnPsiCliTest.OutputsCarryTheSteady...
  #   runs softdob_twin and softdob_learn_psi, estimation_estimate_golden_test's learned_pole
  #   softdob_estimate --observer=learned, EstimateFlagsTest.GainsWithGpShifts... --gp;
  # - Twin.TheTruthIsNotPccButSettlesNearTheNominalPrediction (43 s, 3 s of the 12-segment
  #   truth): TwinCliTest.LogHasTheDocumentedColumnsAndNumbers simulates that truth
  #   (softdob_twin), Twin.WithoutItsExtraEffects... SimulateTwin, problems_inverse_map_test
  #   InvertFrames;
  # - Objective.DeterministicAndIndependentOfThreads (41 s, six objective evaluations; its
  #   claim is bit-for-bit determinism, which the sanitizers do not check):
  #   Tuner.DivergingScenarioDoesNotAbortTheJob evaluates TuningObjective on 2 threads and
  #   TuneCli.TinyJobWritesGainsAndSummary runs a whole tuning job;
  # - Recovery.EquationErrorDampingIsAGoodStart (34 s, mostly simulating ModelTwoLog):
  #   Identify's damping stage starts from EquationErrorDamping (identify.cc), run here by
  #   Recovery.NoisyDampingMonteCarlo (3 runs under ASan) on the same log.
  asan_skip+='|EstimateFlagsTest\.LearnedObserverBeatsConstantOnItsTrainingLog'
  asan_skip+='|Twin\.TheTruthIsNotPccButSettlesNearTheNominalPrediction'
  asan_skip+='|Objective\.DeterministicAndIndependentOfThreads|Recovery\.EquationErrorDampingIsAGoodStart'
  # Two more, 246 of the test-seconds under ASan in the session-7 clean-clone rehearsal
  # (CTestCostData: 124 s and 122 s, the two slowest tests of the stage): the seeded Monte
  # Carlo NEES checks of the covariance's motion term, MotionCovariance.MovingNees... and
  # RestingNees.... The code they run (CalibrateEstimatorCovariance with the motion term, the
  # Estimator with the momentum observer, MotionFeatures) is run here by the shorter
  # MotionCovariance tests: EstimatorMomentumEqualsMomentumObserverByHand,
  # EstimatorMomentumFollowsClosedFormOnModel1, CalibrationRefusesALogWithoutMotion and the
  # covariance file round trips, and the motion term's fit by estimator_test (its
  # DetectingOptions calibrate one and assert has_motion_term); their statistics are
  # checked in the Release stage.
  asan_skip+='|MotionCovariance\.MovingNeesNearNqWithTheMotionTerm|MotionCovariance\.RestingNeesNearNqWithTheMotionTerm'
  # Issue 22's FirstDayTest.PressureArmDefaultsFindTheSameHolds (72 s under ASan, 3 s in
  # Release: softdob_twin's calibration log under the sanitizers): softdob_twin runs here in
  # TwinCliTest, and the tolerance from the data in FirstDayTest.TorqueArmCalibrationFindsItsHolds
  # and InputScales.ToleranceFollowsTheInputsRangeAndNoise.
  asan_skip+='|FirstDayTest\.PressureArmDefaultsFindTheSameHolds'
  (cd "$asan_build" && \
   ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1" \
   UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
   ctest --output-on-failure -j "$jobs" --timeout 900 -E "$asan_skip")
fi
stage "all done"
