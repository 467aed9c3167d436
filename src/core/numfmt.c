#include "cvtbench/core/numfmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int cvt_num_format(double v, char *buf, size_t size)
{
	char tmp[CVT_NUM_MAX];
	if (!isfinite(v))
		return snprintf(buf, size, "%g", v);
	/* whole parts that %g would write in full anyway get no exponent
	 * (3600, not 3.6e+03); 17 significant digits always read back */
	int first = 1;
	if (fabs(v) >= 1 && fabs(v) < 1e15)
		first = (int)floor(log10(fabs(v))) + 1;
	for (int prec = first; prec < 17; prec++) {
		snprintf(tmp, sizeof tmp, "%.*g", prec, v);
		if (strtod(tmp, NULL) == v)
			return snprintf(buf, size, "%s", tmp);
	}
	return snprintf(buf, size, "%.17g", v);
}

struct cvt_num cvt_num(double v)
{
	struct cvt_num n;
	cvt_num_format(v, n.s, sizeof n.s);
	return n;
}
