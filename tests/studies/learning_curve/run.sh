#!/usr/bin/env bash
# Learning curve of the learned shape models on simulated datasets (thesis Fig. 5.4),
# presets nitinol-2mm-820 and cable-3mm-500.  Reproduces the whole study.
#
#   tests/studies/learning_curve/run.sh [BIN]   BIN defaults to build/release/bin/ftwire of this checkout
#   OUT=DIR ...                 where everything is written (default ./learning-curve)
#   CPU="taskset -c 1" ...      prefix of every heavy command (default none)
#   PHASES="data base small mid diag prefix null big diag2 filter" ...   (default: all, in this order)
#   FILTER_HZ=1 ...             cutoff of the `filter` phase's sensing low-pass (butterworth2), Hz
# About 3 h on one core. Results of the run behind the README table: README, "Simulated datasets".
#
# Idempotent: a dataset / model / evaluation whose output already exists is skipped, so the
# script can be interrupted and resumed.  Everything is written under OUT:
#   data/<preset>-test/          test set (simulator seed 101)
#   data/<preset>-train/         training pool (simulator seed 1, 10000 rows, stride 50)
#   data/<preset>-sub<N>/        training set of size N: every k-th row of the pool (see subset.py)
#   data/<preset>[-...]-true/    the same with the simulator's true wrench in tau_x..f_z (diagnostic)
#   models/<preset>-<model>-n<N>-s<seed>.pt, logs/*.train.json (last line of learn train),
#   logs/*.eval.json (last line of ftwire estimate), logs/failures.txt
#   logs/prefix/, models/prefix/  the first variant: N = the first N rows of the pool (contiguous)
#   data/cable-3mm-500-f<Hz>-*/   the `filter` phase: the same test set and pool (same seeds and walk)
#                                 through the sensing low-pass a deployment would run
# Summarise with tests/studies/learning_curve/summarise.py OUT/logs (or OUT/logs/prefix)
set -euo pipefail
# a rebuild may relink the binary while this runs (rc 126 "Permission denied" for a few seconds):
# wait until it is executable again before each command
waitbin() { local i; for i in $(seq 60); do [[ -x $BIN ]] && "$BIN" --help >/dev/null 2>&1 && return 0; sleep 5; done; }
HERE=$(cd "$(dirname "$0")" && pwd)
BIN=$(realpath "${1:-$HERE/../../../build/release/bin/ftwire}")
CPU=${CPU:-}
PHASES=${PHASES:-"data base small mid diag prefix null big diag2 filter"}
FILTER_HZ=${FILTER_HZ:-1}
mkdir -p "${OUT:=$PWD/learning-curve}"
cd "$OUT"
mkdir -p data models logs models/prefix logs/prefix

PRESETS="cable-3mm-500 nitinol-2mm-820"
declare -A RHOA=([cable-3mm-500]=0.018 [nitinol-2mm-820]=0.02026)
# gravity in the base wire frame: meta.json "gravity_base_m_s2" of every simulated dataset
G=0,0,-9.80665

# Test set: simulator seed 101, 1000 rows, one row every 100 mocap frames (1 s apart; 1000 s of walk).
# Training pool: simulator seed 1, 10000 rows, stride 50 (0.5 s apart; 5000 s of walk, ~1200 waypoints).
# Training set of size N: every k-th row of the pool, k = floor(10000/N), the first N of them
# (renumbered 0..N-1). It is bit-identical to `ftwire dataset --seed 1 --stride 50k --samples N`
# (checked: same rows, only the sample index differs), which would cost 5000 simulated s per size.
TEST_SEED=101; TEST_ROWS=1000; TEST_STRIDE=100
TRAIN_SEED=1;  TRAIN_ROWS=10000; TRAIN_STRIDE=50

gen() { # preset kind seed rows stride [ftwire dataset args]
  local d=data/$1-$2
  [[ -f $d/samples.csv && -f $d/meta.json ]] && grep -q '"complete": true' $d/meta.json && return 0
  rm -rf "$d"; waitbin
  $CPU "$BIN" dataset --sim "$1" --samples "$4" --seed "$3" --stride "$5" --out "$d" "${@:6}" </dev/null \
      > logs/data-$1-$2.out 2> logs/data-$1-$2.err
  tail -n 1 logs/data-$1-$2.out
}

truecopy() { # dataset-dir -> dataset-dir-true (tau_x..f_z := true_tau_x..true_f_z)
  [[ -f $1-true/samples.csv ]] && return 0
  mkdir -p $1-true; $CPU python3 "$HERE/truewrench.py" $1/samples.csv $1-true/samples.csv
}

subset() { # preset N [tag] -> data/<preset>[-tag]-sub<N> from data/<preset>[-tag]-train
  local t=${3:+-$3}
  local d=data/$1$t-sub$2
  [[ -f $d/samples.csv ]] && return 0
  mkdir -p $d; $CPU python3 "$HERE/subset.py" data/$1$t-train/samples.csv $2 $d/samples.csv
}

evaluate() { # name logdir estimate-args...
  local name=$1 L=$2; shift 2
  [[ -s $L/$name.eval.json ]] && return 0
  waitbin
  if $CPU "$BIN" estimate "$@" > $L/$name.eval.out 2> $L/$name.eval.err; then
    tail -n 1 $L/$name.eval.out > $L/$name.eval.json
  else
    echo "FAILED rc=$? estimate $name: $(tail -n 2 $L/$name.eval.err)" | tee -a logs/failures.txt
  fi
}

train() { # preset model N seed train-csv test-csv name-suffix logdir modeldir [extra learn-train args]
  local p=$1 m=$2 n=$3 s=$4 tr=$5 te=$6 L=$8 M=$9
  local name=$1$7-$2-n$3-s$4
  shift 9
  local extra=("$@")
  # hybrid: loaded Kirchhoff rod (weight rho*A*g, gravity of the simulated world in the base frame)
  [[ $m == hybrid ]] && extra+=(--physics loaded --gravity $G --rho-a ${RHOA[$p]})
  if [[ ! -s $L/$name.train.json ]]; then
    waitbin
    # the wrench columns tau_x..f_z = what the robot measures (sensing output, uncalibrated),
    # NOT the simulator's true_* wrench (except the -true diagnostic)
    if $CPU "$BIN" learn train --model "$m" --from "$tr" --wire "$p" --seed "$s" "${extra[@]}" \
        --out $M/$name.pt </dev/null > $L/$name.train.out 2> $L/$name.train.err; then
      tail -n 1 $L/$name.train.out > $L/$name.train.json
    else
      echo "FAILED rc=$? train $name: $(tail -n 2 $L/$name.train.err)" | tee -a logs/failures.txt
      return 0
    fi
  fi
  evaluate "$name" $L --from "$te" --backend learned --model $M/$name.pt
  echo "$(date -u +%T) $name $(cut -c1-120 $L/$name.train.json) | $(cat $L/$name.eval.json 2>/dev/null)"
}

sub() { # preset model N seed: the main design (spread subset of the pool, measured wrench)
  subset $1 $3
  train $1 $2 $3 $4 data/$1-sub$3/samples.csv data/$1-test/samples.csv "" logs models
}

for phase in $PHASES; do
  case $phase in
  data)
    for p in $PRESETS; do
      gen $p test  $TEST_SEED  $TEST_ROWS  $TEST_STRIDE
      gen $p train $TRAIN_SEED $TRAIN_ROWS $TRAIN_STRIDE
    done ;;
  base)  # physics baselines on the same test sets (measured wrench, and the true wrench as a diagnostic)
    for p in $PRESETS; do
      truecopy data/$p-test
      for t in test test-true; do
        evaluate $p-$t-analytic logs --from data/$p-$t/samples.csv --backend analytic --wire $p
        evaluate $p-$t-loaded   logs --from data/$p-$t/samples.csv --backend loaded --wire $p --gravity $G --rho-a ${RHOA[$p]}
      done
    done ;;
  small)   # 100, 300 and 1000 samples, seeds 0 1 2
    for n in 100 300 1000; do for s in 0 1 2; do for p in $PRESETS; do for m in fcnn hybrid; do
      sub $p $m $n $s
    done; done; done; done ;;
  mid)     # 3000 samples: seed 0 everywhere, then seeds 1 2 (cable first)
    for p in $PRESETS; do for m in fcnn hybrid; do sub $p $m 3000 0; done; done
    for p in $PRESETS; do for s in 1 2; do for m in fcnn hybrid; do sub $p $m 3000 $s; done; done; done ;;
  diag)    # diagnostic: the same 3000-sample training on the simulator's TRUE wrench, judged on the
           # test set's true wrench: how much of the error is the sensor's (not what the robot has)
    for p in $PRESETS; do
      subset $p 3000; truecopy data/$p-sub3000; truecopy data/$p-test
      for m in fcnn hybrid; do
        train $p $m 3000 0 data/$p-sub3000-true/samples.csv data/$p-test-true/samples.csv -true logs models
      done
    done ;;
  diag2)   # the true-wrench diagnostic's own learning curve on the cable (seed 0; 3000 also seed 1)
    p=cable-3mm-500
    for n in 300 1000; do
      subset $p $n; truecopy data/$p-sub$n
      for m in fcnn hybrid; do
        train $p $m $n 0 data/$p-sub$n-true/samples.csv data/$p-test-true/samples.csv -true logs models
      done
    done
    for m in fcnn hybrid; do
      train $p $m 3000 1 data/$p-sub3000-true/samples.csv data/$p-test-true/samples.csv -true logs models
    done ;;
  prefix)  # first variant: N = the first N rows of the pool (--range 0:N-1), a contiguous recording
    for n in 100 300 1000; do for s in 0 1 2; do for p in $PRESETS; do for m in fcnn hybrid; do
      # at N = 1000: seed 0, and seed 1 except the Nitinol hybrid (what was run before this design was dropped)
      [[ $n == 1000 && ( $s == 2 || ( $s == 1 && $p-$m == nitinol-2mm-820-hybrid ) ) ]] && continue
      train $p $m $n $s data/$p-train/samples.csv data/$p-test/samples.csv "" logs/prefix models/prefix --range 0:$((n - 1))
    done; done; done; done ;;
  null)    # null model: the mean training shape (of the 1000-row subset), no wrench at all
    for p in $PRESETS; do
      [[ -s logs/$p-meanshape.json ]] || { waitbin; $CPU "$BIN" estimate --backend mean --mean-of data/$p-sub1000/samples.csv \
          --from data/$p-test/samples.csv --wire $p 2> logs/$p-meanshape.err | tail -n 1 > logs/$p-meanshape.json; }
      cat logs/$p-meanshape.json
    done ;;
  filter)  # the cable's wrench through the sensing pipeline's low-pass (butterworth2 at FILTER_HZ), as a
           # deployed ftwire-sensing with `filter:` gives it: same seeds, walk and truth as data/test and
           # data/train; models trained and judged on the filtered wrench
    p=cable-3mm-500; f=f$FILTER_HZ; lp=(--filter butterworth2 --cutoff-hz $FILTER_HZ)
    gen $p $f-test  $TEST_SEED  $TEST_ROWS  $TEST_STRIDE  "${lp[@]}"
    gen $p $f-train $TRAIN_SEED $TRAIN_ROWS $TRAIN_STRIDE "${lp[@]}"
    evaluate $p-$f-test-analytic logs --from data/$p-$f-test/samples.csv --backend analytic --wire $p
    evaluate $p-$f-test-loaded   logs --from data/$p-$f-test/samples.csv --backend loaded --wire $p --gravity $G --rho-a ${RHOA[$p]}
    for n in 1000 3000; do for s in 0 1 2; do for m in fcnn hybrid; do
      subset $p $n $f
      train $p $m $n $s data/$p-$f-sub$n/samples.csv data/$p-$f-test/samples.csv -$f logs models
    done; done; done ;;
  big)     # 10000 samples (the whole pool), seed 0
    for p in $PRESETS; do for m in hybrid fcnn; do
      train $p $m 10000 0 data/$p-train/samples.csv data/$p-test/samples.csv "" logs models
    done; done ;;
  esac
done
