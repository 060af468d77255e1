#!/bin/sh
# The clvr executable under mpirun (README "MPI"), on the MPI tests' store:
#  1. success: 3 ranks render a 2-frame turntable; rank 0 alone writes both
#     frames and one stats object with a "ranks" entry per rank;
#  2. failure: CLVR_TEST_FAIL_RANK=2 (a test hook: rank 2's --device-mem
#     becomes 1 KiB) ends all 4 ranks within seconds with a non-zero status,
#     one "clvr: error: rank 2: ..." line, and no image or stats left behind.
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

start=$(date +%s)
CLVR_TEST_FAIL_RANK=2 run -x CLVR_TEST_FAIL_RANK -n 4 "$clvr" render "$store" --size 64x64 --device-mem 230K \
  -o broken.png --stats broken.json 2>fail.err
status=$?
elapsed=$(( $(date +%s) - start ))
cat fail.err
test $status -ne 0 || fail "a failing rank: exit status 0"
test "$(grep -c '^clvr: error:' fail.err)" = 1 || fail "a failing rank: expected exactly one error line"
grep -q '^clvr: error: rank 2: --device-mem 1024 bytes is too small' fail.err || fail "the error line does not name rank 2 and its budget"
test ! -e broken.png && test ! -e broken.json || fail "a failing rank left output behind"
test $elapsed -le 30 || fail "a failing rank took ${elapsed} s to end every rank"
echo "ok: rank 2's failure ended all 4 ranks in ${elapsed} s with one line and no output"
