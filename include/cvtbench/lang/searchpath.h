/*
 * The scenario search path (man cvtbench-scenario(5), SEARCH PATH): where a
 * scenario name that is not a path to an existing file is looked up, on the
 * command line and in `include`. In this order:
 *
 *   each folder of $CVTBENCH_PATH (colon-separated; empty entries skipped)
 *   the checkout's scenarios/ when the working folder is in one (the nearest
 *   folder up that holds scenarios/ and man/cvtbench-scenario.5)
 *   $XDG_DATA_HOME/cvtbench/scenarios   (default ~/.local/share; a relative
 *                                        value is invalid and ignored)
 *   each $XDG_DATA_DIRS entry + /cvtbench/scenarios
 *                                       (default /usr/local/share:/usr/share)
 *   the install prefix's folder, PREFIX/share/cvtbench/scenarios (compiled in)
 *
 * A folder named twice is searched once, where it first appears: by its
 * normalised name or, when it exists, by its device and inode (a symbolic
 * link to it, an absolute spelling). A folder that exists but cannot be
 * searched is skipped with a note (cvt_search_set_note_hook) and the lookup
 * goes on. Only
 * relative names are looked up, and not those starting "./" or "../": they
 * name a file where they stand. Lives in the language layer because it only
 * decides which file `include` and the command line read.
 */
#ifndef CVTBENCH_SEARCHPATH_H
#define CVTBENCH_SEARCHPATH_H

#include <stddef.h>
#include <sys/types.h>

#define CVT_SEARCH_MAX_DIRS 64

struct cvt_search_dir {
	char *path;           /* owned, normalised: "d1", "./d1/" and "d1//" are "d1" */
	const char *origin;   /* "CVTBENCH_PATH", "checkout", "XDG_DATA_HOME", "XDG_DATA_DIRS", "prefix" */
	int err;              /* errno when the folder cannot be searched (a loop, a file
				 in its place, no permission): skipped with a note; 0
				 when usable or missing (missing ones are skipped quietly) */
	int statted;          /* dev/ino are known */
	dev_t dev;
	ino_t ino;
};

struct cvt_search_path {
	struct cvt_search_dir dirs[CVT_SEARCH_MAX_DIRS];
	size_t n;
};

/* Builds the search path from the environment now. Returns 0, -1 when out
 * of memory (sp then holds what was built; free it either way). */
int cvt_search_path_init(struct cvt_search_path *sp);
void cvt_search_path_free(struct cvt_search_path *sp);

/* One scenario found in a folder of the search path. */
struct cvt_search_entry {
	char *name;           /* relative to the folder, e.g. "loads/rough.scn" (owned) */
	size_t dir;           /* index into sp->dirs */
	int hidden;           /* an earlier folder holds the same name */
};

/* Every regular file named *.scn under each folder (sub-folders too, at
 * most 8 deep), folder by folder in search order, sorted by name within a
 * folder. Missing folders are skipped. Returns 0, -1 when out of memory. */
int cvt_search_path_list(const struct cvt_search_path *sp, struct cvt_search_entry **entries,
			 size_t *n);
void cvt_search_entries_free(struct cvt_search_entry *entries, size_t n);

/* Whether a name is looked up on the search path at all (see above). */
int cvt_search_name_searchable(const char *name);

/*
 * Where the scenario NAME is read from. `first` is the name as a path (beside
 * the including file, or as given on the command line): when it exists (of
 * any file type, so the regular-file rule still reports it), or when name is
 * not searchable, it is the answer. Otherwise the first folder of the search
 * path that holds name. Returns 0 with the path in out; 1 when nothing exists
 * (out = first, and `searched`, when not NULL, lists the folders of the
 * search path looked in: "FOLDER, FOLDER, ..."); -1 when a path does not fit in out.
 */
int cvt_search_resolve(const char *name, const char *first, char *out, size_t size,
		       char *searched, size_t ssize);

/* Where the notes of skipped folders go (each once per process); NULL, the
 * default, drops them. Front ends print them ("cvtbench: note: ..."). */
void cvt_search_set_note_hook(void (*hook)(const char *msg));

/* The scenarios on the search path nearest to NAME, for a "did you mean":
 * the same file name in another sub-folder ("scooter-125.scn" ->
 * 'vehicles/scooter-125.scn'), or one or two keys off. Writes up to three,
 * "'A' or 'B'", into buf; returns how many (0: buf is ""). */
int cvt_search_suggest(const char *name, char *buf, size_t size);

/* PATH itself when shorter than size, else its head, "..." and its tail,
 * so that a message naming a long path keeps its reason. Returns buf. */
const char *cvt_search_shown(const char *path, char *buf, size_t size);

#endif
