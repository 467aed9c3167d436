#!/bin/sh
# A cvtbench sweep on a Slurm cluster: one shard per array task, then a
# merge job that runs once every shard has succeeded.
#
#   scripts/slurm-sweep.sh SHARDS OUT.csv SWEEP-ARGUMENTS...
#   scripts/slurm-sweep.sh 40 peak.csv --vary ct=5:20:1 --vary rate=0.06:0.5:0.01 --metric peak_twist
#
# Run on the login node: submits an array of SHARDS tasks; task K runs
# `cvtbench sweep SWEEP-ARGUMENTS --shard K/SHARDS` into OUT.parts/part-K.csv,
# then a job depending on the whole array (afterok) runs
# `cvtbench sweep --merge OUT.parts/part-*.csv` into OUT.csv, which checks
# that no point is missing or doubled. A failed task leaves the merge
# pending (scancel it, resubmit the task with --array=K). The folder must be
# on a file system the compute nodes share. $CVTBENCH names the binary
# (default: cvtbench on PATH); sbatch options go in the #SBATCH lines below
# or in $SBATCH_* variables; each task uses its --cpus-per-task as --jobs.
#
#SBATCH --job-name=cvtbench-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
set -eu
usage() { echo "usage: slurm-sweep.sh SHARDS OUT.csv SWEEP-ARGUMENTS..." >&2; exit 2; }
[ $# -ge 3 ] || usage
shards=$1 out=$2
shift 2
case $shards in '' | *[!0-9]* | 0) usage ;; esac
parts=${out%.csv}.parts
bin=${CVTBENCH:-cvtbench}

case ${CVT_SLURM_ROLE:-submit} in
submit)
	mkdir -p "$parts"
	array=$(sbatch --parsable --array="1-$shards" --output="$parts/slurm-%a.log" \
		--export=ALL,CVT_SLURM_ROLE=shard "$0" "$shards" "$out" "$@")
	array=${array%%;*}
	merge=$(sbatch --parsable --dependency="afterok:$array" --cpus-per-task=1 \
		--output="$parts/slurm-merge.log" --export=ALL,CVT_SLURM_ROLE=merge "$0" "$shards" "$out" "$@")
	echo "submitted shards as job $array (1-$shards), the merge as job ${merge%%;*}: $out"
	;;
shard)
	k=${SLURM_ARRAY_TASK_ID:?not in a Slurm array task}
	# temp + rename: a task that dies leaves no part that looks whole; a
	# point that failed (exit 1) is a row of the sweep like any other, so the
	# part counts and the merge reports it
	rc=0
	"$bin" sweep "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$k/$shards" \
		>"$parts/part-$k.csv.tmp" || rc=$?
	[ "$rc" -le 1 ] || { rm -f "$parts/part-$k.csv.tmp"; exit "$rc"; }
	mv "$parts/part-$k.csv.tmp" "$parts/part-$k.csv"
	;;
merge)
	rc=0
	"$bin" sweep --merge "$parts"/part-*.csv >"$out.tmp" || rc=$?
	if [ "$rc" -le 1 ]; then mv "$out.tmp" "$out"; else rm -f "$out.tmp"; fi
	exit "$rc"
	;;
*)
	echo "slurm-sweep.sh: unknown CVT_SLURM_ROLE '$CVT_SLURM_ROLE'" >&2
	exit 2
	;;
esac
