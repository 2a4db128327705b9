/*
 * shearwarp_docs.c - the documentation made from shearwarp's option table
 * (shearwarp_options.c): the OPTIONS section of the man page, every option
 * with its full help, and the README's usage block, one line an option.
 * Each goes between its two marker lines in its file; the rest of the
 * file is written by hand and left as it is.
 *
 *   shearwarp_docs MANPAGE README          rewrite the parts out of date
 *   shearwarp_docs --check MANPAGE README  exit 1 naming those out of date
 *
 * make docs runs the first; a test of make test runs the second.
 */
#include <stdlib.h>
#include <string.h>

#include "shearwarp_cli.h"

#define FIX_COMMAND "make docs"

static const char man_begin[] = ".\\\" BEGIN OPTIONS: made from tools/shearwarp_options.c by "
                                "make docs\n";
static const char man_end[] = ".\\\" END OPTIONS\n";
static const char readme_begin[] = "<!-- BEGIN shearwarp usage: made from "
                                   "tools/shearwarp_options.c by make docs -->\n";
/* Columns of the usage block's "also:" lines. */
#define README_WIDTH 76

static const char readme_end[] = "<!-- END shearwarp usage -->\n";

/* ---- the man page ----------------------------------------------------- */

/* s in roff: '-' and '\' escaped, a line that starts with '.' or '\''
   kept from being read as a request. */
static void roff_text(FILE *f, const char *s, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        if ((i == 0 || s[i - 1] == '\n') && (s[i] == '.' || s[i] == '\''))
            fputs("\\&", f);
        if (s[i] == '-')
            fputs("\\-", f);
        else if (s[i] == '\\')
            fputs("\\e", f);
        else
            fputc(s[i], f);
    }
}

/* An option's name and value as a .TP tag: names bold, the value's name
   italic, the words of a choice such as on|off bold. */
static void man_tag_entry(FILE *f, const option_spec *spec)
{
    const char *a, *bar;
    if (spec->alias != NULL) {
        fputs("\\fB", f);
        roff_text(f, spec->alias, strlen(spec->alias));
        fputs("\\fR, ", f);
    }
    fputs("\\fB", f);
    roff_text(f, spec->name, strlen(spec->name));
    fputs("\\fR", f);
    if (spec->arg == NULL)
        return;
    if (strchr(spec->arg, '|') == NULL) {
        fputs(" \\fI", f);
        roff_text(f, spec->arg, strlen(spec->arg));
        fputs("\\fR", f);
        return;
    }
    fputc(' ', f);
    for (a = spec->arg;; a = bar + 1) {
        bar = strchr(a, '|');
        fputs("\\fB", f);
        roff_text(f, a, bar != NULL ? (size_t)(bar - a) : strlen(a));
        fputs("\\fR", f);
        if (bar == NULL)
            break;
        fputc('|', f);
    }
}

static void man_options(FILE *f)
{
    const option_spec *end = option_table + option_count, *spec, *joined;
    int section = -1;

    fputs(".SH OPTIONS\n"
          "The options in the order and sections of\n"
          ".BR \"shearwarp \\-\\-help\" .\n"
          "An option's value follows it as the next argument or after\n"
          ".BR = ,\n"
          "as in\n"
          ".BR \\-\\-size=256x256 .\n",
          f);
    for (spec = option_table; spec < end; spec++) {
        if ((int)spec->section != section) {
            section = (int)spec->section;
            fprintf(f, ".SS %s\n", option_sections[section].title);
        }
        if (spec->flags & OPT_JOINS_PREVIOUS)
            continue;
        fputs(".TP\n", f);
        man_tag_entry(f, spec);
        for (joined = spec + 1; joined < end && (joined->flags & OPT_JOINS_PREVIOUS);
             joined++) {
            fputc(' ', f);
            man_tag_entry(f, joined);
        }
        fputc('\n', f);
        roff_text(f, spec->help, strlen(spec->help));
        fputc('\n', f);
    }
}

/* ---- the README ------------------------------------------------------- */

/* A section's options that the README names only: "  also: --a, --b",
   wrapped to the block's width. */
static void readme_also(FILE *f, const option_spec *first, const option_spec *end)
{
    const option_spec *spec;
    size_t col = 0;
    for (spec = first; spec < end && spec->section == first->section; spec++) {
        const size_t n = strlen(spec->name);
        if (!(spec->flags & OPT_README_NAME) || (spec->flags & OPT_JOINS_PREVIOUS))
            continue;
        if (col == 0) {
            fputs("  also:", f);
            col = 7;
        } else if (col + 2 + n > README_WIDTH) {
            fputs(",\n       ", f);
            col = 7;
        } else {
            fputc(',', f);
            col++;
        }
        fprintf(f, " %s", spec->name);
        col += 1 + n;
    }
    if (col > 0)
        fputc('\n', f);
}

static void readme_usage(FILE *f)
{
    const option_spec *end = option_table + option_count, *spec;
    char label[128];

    fputs("`shearwarp --help` and `man shearwarp` describe every option in full;\n"
          "in short:\n"
          "\n"
          "```\n",
          f);
    fprintf(f, "%s\n", help_synopsis);
    for (spec = option_table; spec < end; spec++) {
        if (spec == option_table || spec->section != spec[-1].section)
            fprintf(f, "%s:\n", option_sections[spec->section].title);
        if (!(spec->flags & (OPT_JOINS_PREVIOUS | OPT_README_NAME))) {
            option_label(spec, label, sizeof(label));
            fprintf(f, "  %-21s %s\n", label, spec->summary);
        }
        if (spec + 1 == end || spec[1].section != spec->section) {
            const option_spec *first = spec;
            while (first > option_table && first[-1].section == spec->section)
                first--;
            readme_also(f, first, end);
        }
    }
    fputs("```\n", f);
}

/* ---- splicing --------------------------------------------------------- */

/* The whole file (malloc'ed, NUL-terminated), or NULL with the reason said. */
static char *read_whole(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *text = NULL;
    long n;

    if (f == NULL || fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 ||
        fseek(f, 0, SEEK_SET) != 0 || (text = calloc((size_t)n + 1, 1)) == NULL ||
        fread(text, 1, (size_t)n, f) != (size_t)n) {
        fprintf(stderr, "shearwarp_docs: cannot read %s\n", path);
        free(text);
        text = NULL;
    }
    if (f != NULL)
        fclose(f);
    return text;
}

/* text with the part between the lines begin and end made by make_part
   (malloc'ed); NULL, the reason said, if a marker is missing. */
static char *splice(const char *text, const char *path, const char *begin, const char *end,
                    void (*make_part)(FILE *))
{
    const char *from = strstr(text, begin), *to;
    char *out = NULL;
    size_t size = 0;
    FILE *m;

    to = from != NULL ? strstr(from + strlen(begin), end) : NULL;
    if (to == NULL) {
        fprintf(stderr, "shearwarp_docs: %s lacks the line '%.*s' or the line '%.*s'\n", path,
                (int)strlen(begin) - 1, begin, (int)strlen(end) - 1, end);
        return NULL;
    }
    from += strlen(begin);
    if ((m = open_memstream(&out, &size)) == NULL)
        return NULL;
    fwrite(text, 1, (size_t)(from - text), m);
    make_part(m);
    fputs(to, m);
    fclose(m);
    return out;
}

/* Compare path with what it should be; rewrite it unless check. Returns
   0 when it is (or now is) up to date. */
static int update(const char *path, const char *begin, const char *end,
                  void (*make_part)(FILE *), int check)
{
    char *have = read_whole(path),
         *want = have != NULL ? splice(have, path, begin, end, make_part) : NULL;
    cli_outfile of;
    int rc = 0;

    if (want == NULL || strcmp(have, want) == 0) {
        rc = want == NULL;
    } else if (check) {
        fprintf(stderr,
                "shearwarp_docs: %s is out of date with the option table "
                "(tools/shearwarp_options.c); run '%s'\n",
                path, FIX_COMMAND);
        rc = 1;
    } else {
        if ((rc = cli_outfile_open(path, &of)) == 0) {
            fputs(want, of.f);
            rc = cli_outfile_commit(&of);
        }
        if (rc != 0)
            fprintf(stderr, "shearwarp_docs: %s\n", of.error);
        else
            printf("shearwarp_docs: wrote %s\n", path);
    }
    free(have);
    free(want);
    return rc != 0;
}

int main(int argc, char **argv)
{
    const int check = argc > 1 && strcmp(argv[1], "--check") == 0;
    int failed;

    if (argc != 3 + check) {
        fprintf(stderr, "Usage: shearwarp_docs [--check] MANPAGE README\n");
        return EXIT_USAGE;
    }
    failed = update(argv[1 + check], man_begin, man_end, man_options, check);
    failed |= update(argv[2 + check], readme_begin, readme_end, readme_usage, check);
    return failed ? 1 : 0;
}
