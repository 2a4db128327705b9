/*
 * shearwarp_quote.c - command lines written for a shell to read: the one
 * kept in the images' metadata, and the ffmpeg command suggested after an
 * animation. Each word is quoted only where it needs it.
 */
#include <stdlib.h>
#include <string.h>

#include "shearwarp_cli.h"

#define VIDEO_FPS 24

/* Append s to the buffer as one shell word. */
static void shell_word(char **buf, size_t *len, size_t *cap, const char *s)
{
    static const char safe[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                               "0123456789%+,-./:=@_";
    size_t need = 4 * strlen(s) + 4, i;
    int quote = *s == '\0' || strspn(s, safe) != strlen(s);
    char *p;

    if (*buf == NULL)
        return;
    if (*len + need >= *cap) {
        *cap = 2 * (*len + need);
        p = realloc(*buf, *cap);
        if (p == NULL) {
            free(*buf);
            *buf = NULL;
            return;
        }
        *buf = p;
    }
    p = *buf + *len;
    if (*len > 0)
        *p++ = ' ';
    if (quote)
        *p++ = '\'';
    for (i = 0; s[i]; i++) {
        if (s[i] == '\'') { /* close, escaped quote, reopen */
            memcpy(p, "'\\''", 4);
            p += 4;
        } else {
            *p++ = s[i];
        }
    }
    if (quote)
        *p++ = '\'';
    *p = '\0';
    *len = (size_t)(p - *buf);
}

/* word without the folders of the file it names: "a/b/head.nii" ->
   "head.nii", "--tf=a/skin.tf" -> "--tf=skin.tf"; malloc'ed. A name
   ending in '/' is a folder and left whole. */
static char *without_folder(const char *word)
{
    const char *eq = strncmp(word, "--", 2) == 0 ? strchr(word, '=') : NULL;
    const char *name = eq != NULL ? eq + 1 : word, *slash = strrchr(name, '/');
    const size_t keep = (size_t)(name - word);
    char *out;
    if (slash == NULL || slash[1] == '\0')
        slash = name - 1;
    out = malloc(keep + strlen(slash + 1) + 1);
    if (out != NULL) {
        memcpy(out, word, keep);
        strcpy(out + keep, slash + 1);
    }
    return out;
}

char *quote_command_line(int argc, char **argv, const unsigned char *omit)
{
    size_t len = 0, cap = 256;
    char *buf = malloc(cap), *short_word;
    int i;
    if (buf != NULL)
        buf[0] = '\0';
    for (i = 0; i < argc; i++) {
        const int how = omit != NULL ? omit[i] : OMIT_NONE;
        if (how == OMIT_WORD)
            continue;
        if (how == OMIT_FOLDER && (short_word = without_folder(argv[i])) != NULL) {
            shell_word(&buf, &len, &cap, short_word);
            free(short_word);
        } else
            shell_word(&buf, &len, &cap, i == 0 ? "shearwarp" : argv[i]);
    }
    return buf;
}

/* The video to suggest: the pattern's text before its conversion, less
   trailing separators, plus .mp4 ("head_%04d.png" -> "head.mp4"). */
static void video_name(const char *pat_text, char *out, size_t size)
{
    const char *c = pat_text;
    size_t n;
    while (*c && !(c[0] == '%' && c[1] != '%'))
        c += c[0] == '%' ? 2 : 1;
    n = (size_t)(c - pat_text);
    while (n > 0 && strchr("_-. ", pat_text[n - 1]) != NULL)
        n--;
    if (n == 0 || pat_text[n - 1] == '/')
        snprintf(out, size, "%.*svideo.mp4", (int)n, pat_text);
    else
        snprintf(out, size, "%.*s.mp4", (int)n, pat_text);
}

void quote_video_hint(const options *o)
{
    size_t len = 0, cap = 512;
    char *cmd = malloc(cap), start[32], frames[32], fps[16], video[4096];
    int odd = (o->width | o->height) & 1;

    if (cmd == NULL)
        return;
    cmd[0] = '\0';
    snprintf(fps, sizeof(fps), "%d", VIDEO_FPS);
    snprintf(start, sizeof(start), "%u", o->first);
    snprintf(frames, sizeof(frames), "%u", o->last - o->first + 1);
    video_name(o->output, video, sizeof(video));
    shell_word(&cmd, &len, &cap, "ffmpeg");
    shell_word(&cmd, &len, &cap, "-framerate");
    shell_word(&cmd, &len, &cap, fps);
    if (o->format == OUT_EXR) { /* EXR is linear: show it as sRGB */
        shell_word(&cmd, &len, &cap, "-apply_trc");
        shell_word(&cmd, &len, &cap, "iec61966_2_1");
    }
    shell_word(&cmd, &len, &cap, "-start_number");
    shell_word(&cmd, &len, &cap, start);
    shell_word(&cmd, &len, &cap, "-i");
    shell_word(&cmd, &len, &cap, o->output);
    shell_word(&cmd, &len, &cap, "-frames:v");
    shell_word(&cmd, &len, &cap, frames);
    if (odd) {
        shell_word(&cmd, &len, &cap, "-vf");
        shell_word(&cmd, &len, &cap, "pad=ceil(iw/2)*2:ceil(ih/2)*2");
    }
    shell_word(&cmd, &len, &cap, "-c:v");
    shell_word(&cmd, &len, &cap, "libx264");
    shell_word(&cmd, &len, &cap, "-pix_fmt");
    shell_word(&cmd, &len, &cap, "yuv420p");
    shell_word(&cmd, &len, &cap, video);
    if (cmd == NULL)
        return;
    if (odd)
        say("warning: the size %ux%u is odd, which H.264 refuses; the command "
            "below pads it by a pixel",
            (unsigned)o->width, (unsigned)o->height);
    say("to make a video: %s", cmd);
    free(cmd);
}
