#!/bin/sh
# The clvr executable under mpirun (README "MPI"), on the MPI tests' store:
#  1. success: 3 ranks render a 2-frame turntable; rank 0 alone writes both
#     frames and one stats object with a "ranks" entry per rank;
#  2. failure: each of three failures on one rank ends all 4 ranks within
#     seconds with a non-zero status, one "clvr: error: rank R: reason" line
#     and no image or stats left behind: a budget too small
#     (CLVR_TEST_FAIL_RANK=2, a test hook: rank 2's --device-mem becomes
#     1 KiB), no device (CLVR_TEST_FAIL_RANK=3:device), and a corrupt brick
#     in the middle of the volume, which only its owner reads, in frame 1
#     of 2 (after every rank has planned);
#  3. a warning that every rank gives is printed once.
# usage: mpi_cli_test.sh CLVR MPIEXEC STORE WORKDIR
set -u
clvr=$1 mpiexec=$2 store=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
run() { "$mpiexec" --oversubscribe --allow-run-as-root -x POCL_MAX_PTHREAD_COUNT=1 "$@"; }
fail() { echo "FAIL: $*"; exit 1; }

run -n 3 "$clvr" render "$store" --size 64x64 --device-mem 230K --frames 2 --composite direct-send \
  -o frame.png --stats stats.json 2>ok.err || { cat ok.err; fail "3 ranks: exit status $?"; }
test -f frame_0000.png && test -f frame_0001.png || fail "3 ranks: frames missing"
ranks=$(python3 -c "import json; j=json.load(open('stats.json')); print(len(j['ranks']), j['mpi']['scheme'], len(j['frames']))")
test "$ranks" = "3 direct-send 2" || fail "3 ranks: stats say '$ranks'"
test "$(grep -c 'clvr: wrote' ok.err)" = 1 || { cat ok.err; fail "3 ranks: expected one 'wrote' line"; }
echo "ok: 3 ranks wrote 2 frames and stats with 3 ranks"

# A warning every rank gives (a --lod past the store's 2 pyramid levels) is printed once.
run -n 3 "$clvr" render "$store" --size 32x32 --lod 5 -o lod.png 2>lod.err || { cat lod.err; fail "--lod 5: exit status $?"; }
test "$(grep -c '^clvr: warning: --lod 5: .* has pyramid levels 1 to 2; blocks are drawn from level 2' lod.err)" = 1 || { cat lod.err; fail "--lod 5: expected one warning line"; }
echo "ok: a warning of every rank printed once"

# expect_failure NAME PATTERN [ENV=VALUE] -- MPIRUN ARGS: one clean failure.
expect_failure() {
  name=$1 pattern=$2
  shift 2
  start=$(date +%s)
  env "$@" -o "$name.png" --stats "$name.json" 2>"$name.err"
  status=$?
  elapsed=$(( $(date +%s) - start ))
  cat "$name.err"
  test $status -ne 0 || fail "$name: exit status 0"
  test "$(grep -c '^clvr: error:' "$name.err")" = 1 || fail "$name: expected exactly one error line"
  grep -q "^clvr: error: $pattern" "$name.err" || fail "$name: the error line is not '$pattern...'"
  test ! -e "$name.png" && test ! -e "$name.json" && test ! -e "${name}_0000.png" || fail "$name: output left behind"
  test $elapsed -le 30 || fail "$name: took ${elapsed} s to end every rank"
  echo "ok: $name ended all ranks in ${elapsed} s with one line and no output"
}
mpi="$mpiexec --oversubscribe --allow-run-as-root -x POCL_MAX_PTHREAD_COUNT=1 -x CLVR_TEST_FAIL_RANK -n 4 $clvr render"
expect_failure budget 'rank 2: --device-mem 1024 bytes is too small' CLVR_TEST_FAIL_RANK=2 \
  $mpi "$store" --size 64x64 --device-mem 230K
expect_failure device 'rank 3: ' CLVR_TEST_FAIL_RANK=3:device $mpi "$store" --size 64x64
# Brick 13 is the centre of the 3x3x3 grid; flip one of its bytes in a copy.
cp -r "$store" corrupt.clvr
offset=$(python3 -c "import json; b=json.load(open('corrupt.clvr/manifest.json'))['bricks'][13]; print(b['offset'] + b['bytes'] // 2)")
python3 -c "
f = open('corrupt.clvr/bricks.bin', 'r+b'); f.seek($offset); b = f.read(1); f.seek($offset); f.write(bytes([b[0] ^ 0xff]))"
expect_failure corrupt 'rank [0-9]: .*brick 13 is corrupt' CLVR_TEST_FAIL_RANK=-1 \
  $mpi corrupt.clvr --size 64x64 --frames 2
