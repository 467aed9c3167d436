/*
 * Key names of the command language (command.h): `bind`'s KEY, read
 * (cvt_key_parse) and written back (cvt_key_name).
 */
#include "cvtbench/lang/command.h"
#include "cvtbench/core/params.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

/* ---- keys ---- */

static const char *const key_names[] = {
	"Up", "Down", "Left", "Right", "Enter", "Tab", "Esc", "Backspace",
	"Home", "End", "PageUp", "PageDown", "Insert", "Delete",
	"F1", "F2", "F3", "F4", "F5", "F6", "F7", "F8", "F9", "F10", "F11", "F12",
};
#define NKEYNAMES (sizeof key_names / sizeof key_names[0])

int cvt_key_parse(const char *text, int *key, struct cvt_error *err)
{
	size_t len = strlen(text);
	if (len == 1 && (unsigned char)text[0] >= 0x20 && (unsigned char)text[0] < 0x7f) {
		*key = (unsigned char)text[0];
		return 0;
	}
	if (len < 3 || text[0] != '<' || text[len - 1] != '>')
		return cvt_error_set(err, "invalid key '%s' (a single character or a name like <Up>)", text);
	char name[32];
	if (len - 2 >= sizeof name)
		return cvt_error_set(err, "unknown key '%s'", text);
	memcpy(name, text + 1, len - 2);
	name[len - 2] = '\0';
	for (size_t k = 0; k < NKEYNAMES; k++) {
		if (!strcasecmp(name, key_names[k])) {
			*key = CVT_KEY_NAMED + (int)k;
			return 0;
		}
	}
	if (!strcasecmp(name, "Space")) {
		*key = ' ';
		return 0;
	}
	if (!strcasecmp(name, "Hash")) {
		*key = '#';
		return 0;
	}
	if ((name[0] == 'C' || name[0] == 'c') && name[1] == '-' && name[2] && !name[3]) {
		int ch = name[2] | 0x20;
		if (ch >= 'a' && ch <= 'z') {
			*key = ch - 'a' + 1;
			return 0;
		}
	}
	const char *all[NKEYNAMES + 4];
	char bracketed[NKEYNAMES + 3][16];
	size_t n = 0;
	for (size_t k = 0; k < NKEYNAMES; k++) {
		snprintf(bracketed[n], sizeof bracketed[n], "<%s>", key_names[k]);
		all[n] = bracketed[n];
		n++;
	}
	all[n++] = "<Space>";
	all[n++] = "<Hash>";
	all[n] = NULL;
	const char *close = cvt_suggest(text, all);
	if (close)
		return cvt_error_set(err, "unknown key '%s' (did you mean '%s'?)", text, close);
	return cvt_error_set(err, "unknown key '%s'", text);
}

void cvt_key_name(int key, char *buf, size_t size)
{
	if (key == ' ')
		snprintf(buf, size, "<Space>");
	else if (key == '#')
		snprintf(buf, size, "<Hash>");
	else if (key > 0x20 && key < 0x7f)
		snprintf(buf, size, "%c", key);
	else if (key >= 1 && key <= 26)
		snprintf(buf, size, "<C-%c>", 'a' + key - 1);
	else if (key >= CVT_KEY_NAMED && key < CVT_KEY_LIMIT)
		snprintf(buf, size, "<%s>", key_names[key - CVT_KEY_NAMED]);
	else
		snprintf(buf, size, "<?>");
}
