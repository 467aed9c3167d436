/*
 * The chart layouts (see tui_impl.h): the four built in and the custom one
 * `chart` makes, and the fixed scales that belong to a layout's charts.
 */
#include "tui_impl.h"

#include <math.h>
#include <stdio.h>

/* ---- layouts ---- */

void tui_add_layout(struct cvt_tui *t, const char *name, int n, const struct tui_chart_spec *c)
{
	if (t->nlayouts >= TUI_MAX_LAYOUTS)
		return;
	struct tui_layout *l = &t->layouts[t->nlayouts++];
	snprintf(l->name, sizeof l->name, "%s", name);
	l->ncharts = n;
	for (int k = 0; k < n; k++)
		l->charts[k] = c[k];
}

void tui_default_layouts(struct cvt_tui *t)
{
#define CH(name) cvt_channel_find(name)
	struct tui_chart_spec drive[] = {
		{ "velocity v_kmh", 1, { CH("v_kmh") }, 0, 0 },
		{ "wheel torque T_s", 1, { CH("torque") }, 0, 0 },
		{ "pulley radii", 2, { CH("rp"), CH("rs") }, 0, 0 },
	};
	struct tui_chart_spec spring[] = {
		{ "spring twist", 1, { CH("twist") }, 0, 0 },
		{ "speed ratio", 1, { CH("ratio") }, 0, 0 },
		{ "belt angle delta_deg", 1, { CH("delta_deg") }, 0, 0 },
		{ "primary speed n_p_rpm", 1, { CH("n_p_rpm") }, 0, 0 },
	};
	struct tui_chart_spec power[] = {
		{ "power", 2, { CH("power_e"), CH("power_wheel") }, 0, 0 },
		{ "road load T_ex", 1, { CH("torque_load") }, 0, 0 },
		{ "axial sheave speeds", 2, { CH("vax_p"), CH("vax_s") }, 0, 0 },
	};
	/* engine rpm against speed, with the ratio stops' lines and the clutch's
	 * engagement: the picture tuners read a CVT change off */
	struct tui_chart_spec shift[] = {
		{ "shift curve n_p_rpm vs v_kmh", 1, { CH("n_p_rpm") }, CH("v_kmh"), 1 },
		{ "speed ratio", 1, { CH("ratio") }, 0, 0 },
	};
#undef CH
	t->nlayouts = 0;
	tui_add_layout(t, "drive line", 3, drive);
	tui_add_layout(t, "spring and ratio", 4, spring);
	tui_add_layout(t, "power and load", 3, power);
	tui_add_layout(t, "shift curve", 2, shift);
	t->layout = 0;
}

void tui_reset_fixed(struct cvt_tui *t)
{
	for (int k = 0; k < TUI_MAX_CHARTS; k++)
		t->fixed_lo[k] = t->fixed_hi[k] = NAN;
}
