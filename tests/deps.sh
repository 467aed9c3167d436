#!/bin/sh
# Checks for Debian packages and installs only what is missing: `deps.sh
# build` (the default) what the build needs, `deps.sh test` what the tests
# need (cmocka, tmux, gnuplot, mandoc, man-db, GNU parallel, valgrind, locale sources). Probes headers, pkg-config and
# commands rather than dpkg, so a machine with the libraries built by hand
# is left alone.
what=${1:-build}
missing=""
probe_header() { # header package
	printf '#include <%s>\n' "$1" | ${CC:-cc} -E -x c - >/dev/null 2>&1 || missing="$missing $2"
}
probe_cmd() { # command package
	command -v "$1" >/dev/null 2>&1 || missing="$missing $2"
}
case "$what" in
build)
	probe_cmd pkg-config pkg-config
	probe_header cvode/cvode.h libsundials-dev
	probe_header ncurses.h libncurses-dev
	probe_header readline/readline.h libreadline-dev
	probe_header fftw3.h libfftw3-dev
	probe_header csv.h libcsv-dev
	probe_header gsl/gsl_multifit_nlinear.h libgsl-dev
	;;
test)
	printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <cmocka.h>\n' |
		${CC:-cc} -E -x c - >/dev/null 2>&1 || missing="$missing libcmocka-dev"
	probe_cmd tmux tmux
	probe_cmd gnuplot gnuplot-nox
	probe_cmd mandoc mandoc
	# test_docs reads the pages as man shows them at 80 columns
	probe_cmd man man-db
	probe_cmd groff groff-base
	probe_cmd parallel parallel
	probe_cmd valgrind valgrind
	# test_locale builds a decimal-comma locale from its source
	[ -f /usr/share/i18n/locales/de_DE ] || missing="$missing locales"
	;;
*)
	echo "usage: deps.sh build|test" >&2
	exit 2
	;;
esac
[ -z "$missing" ] && exit 0
echo "deps: installing missing packages:$missing"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo=sudo
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q >/dev/null && $sudo apt-get install -y -q $missing >/dev/null || {
	echo "deps: could not install:$missing (install them, then run make again)" >&2
	exit 1
}
