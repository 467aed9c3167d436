#!/bin/sh
# Makes a synthetic data-logger CSV from a model run: another setup (--set),
# Gaussian noise with a seed, a time offset, any form cvtbench's log reader
# takes (cvtbench(1), MEASURED LOGS). For trying --log without a logger, and
# for the tests that hold the scoring against known answers.
#
#   scripts/make-log.sh [options] [SCENARIO] > log.csv
#     --set NAME=VALUE   a parameter of the run that makes the log (repeatable)
#     --noise-rpm S      Gaussian noise of S rpm on the engine rpm (default 0)
#     --noise-kmh S      Gaussian noise of S km/h on the speed (default 0)
#     --seed N           the noise's seed (default 1)
#     --offset T         add T s to the time (default 0)
#     --every DT         the log's interval in s (default 0.01: 100 Hz)
#     --form F           plain: time,rpm,speed in s, rpm, km/h (the default)
#                        units: quoted headers with units: ms, rad/s, mph
#                        semicolon: BOM, CRLF, semicolons, s, 1/min, m/s
#                        tab: tab separated, Hz and km/h
#                        racecapture: RaceCapture's header; speed at half
#                        the rate (every other speed cell empty); a throttle
#     --cvtbench BIN     the program (default: cvtbench on PATH, else build/cvtbench)
set -eu
bin=
sets=
noise_rpm=0
noise_kmh=0
seed=1
offset=0
every=0.01
form=plain
scenario=
usage() { sed -n '7,21p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
	case $1 in
	--set) sets="$sets --set $2"; shift 2 ;;
	--noise-rpm) noise_rpm=$2; shift 2 ;;
	--noise-kmh) noise_kmh=$2; shift 2 ;;
	--seed) seed=$2; shift 2 ;;
	--offset) offset=$2; shift 2 ;;
	--every) every=$2; shift 2 ;;
	--form) form=$2; shift 2 ;;
	--cvtbench) bin=$2; shift 2 ;;
	-h|--help) usage ;;
	-*) echo "make-log.sh: unknown option '$1'" >&2; usage ;;
	*) scenario=$1; shift ;;
	esac
done
case $form in plain|units|semicolon|tab|racecapture) ;; *) echo "make-log.sh: unknown form '$form'" >&2; exit 2 ;; esac
if [ -z "$bin" ]; then
	bin=$(command -v cvtbench || true)
	[ -n "$bin" ] || bin=$(dirname "$0")/../build/cvtbench
fi
run=$(mktemp "${TMPDIR:-/tmp}/make-log.XXXXXX")
trap 'rm -f "$run"' EXIT
# shellcheck disable=SC2086 # the --set words split on purpose
"$bin" run ${scenario:+"$scenario"} $sets --csv "$run" --every "$every" >/dev/null || exit $?
LC_ALL=C awk -F, -v form="$form" -v nr="$noise_rpm" -v nv="$noise_kmh" -v seed="$seed" -v off="$offset" '
function gauss(   u, v) {   # Box-Muller
	do u = rand(); while (u <= 0)
	v = rand()
	return sqrt(-2 * log(u)) * cos(6.283185307179586 * v)
}
BEGIN { srand(seed); pi = 3.141592653589793 }
NR == 1 {
	for (i = 1; i <= NF; i++) col[$i] = i
	if (form == "plain") print "time,rpm,speed"
	else if (form == "units") print "\"Time [ms]\",\"Engine Speed (rad/s)\",\"GPS Speed [mph]\""
	else if (form == "semicolon") printf "\357\273\277Time (s);RPM (1/min);Speed [m/s]\r\n"
	else if (form == "tab") print "timestamp\tengine speed [Hz]\tvehicle speed [km/h]"
	else print "\"Interval\"|\"ms\"|0|0|100,\"RPM\"|\"rpm\"|0|12000|100,\"Speed\"|\"kph\"|0|200|50,\"TPS\"|\"%\"|0|100|100"
	next
}
{
	t = $col["t"] + off
	n = $col["n_p_rpm"] + (nr > 0 ? nr * gauss() : 0)
	v = $col["v_kmh"] + (nv > 0 ? nv * gauss() : 0)
	if (form == "plain") printf "%.6f,%.6f,%.6f\n", t, n, v
	else if (form == "units") printf "%.3f,%.9f,%.9f\n", t * 1000, n * 2 * pi / 60, v / 1.609344
	else if (form == "semicolon") printf "%.6f;%.6f;%.9f\r\n", t, n, v / 3.6
	else if (form == "tab") printf "%.6f\t%.9f\t%.6f\n", t, n / 60, v
	else {
		th = ("throttle" in col) ? $col["throttle"] * 100 : 100
		if ((NR - 2) % 2) printf "%.3f,%.6f,,%.4f\n", t * 1000, n, th
		else printf "%.3f,%.6f,%.6f,%.4f\n", t * 1000, n, v, th
	}
}' "$run"
