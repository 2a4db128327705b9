/*
 * shearwarp_memory.c - how much memory the run may take, for --max-memory
 * and its default: the least of the machine's available memory
 * (MemAvailable in /proc/meminfo, what can be had without swapping) and
 * the limit of the process's memory cgroup (v2 memory.max, v1
 * memory.limit_in_bytes). The limit, not the limit less the cgroup's
 * usage: the usage counts the page cache, which the kernel gives back
 * under pressure, and a cgroup full of cached files would refuse
 * everything.
 * The library refuses a volume whose render needs more before it
 * allocates it (sw_volume_desc.max_memory), so a small file that
 * describes a huge volume fails at once instead of driving the machine
 * into swap or the cgroup into the OOM killer.
 */
#include <stdlib.h>
#include <string.h>

#include "shearwarp_cli.h"

/* The first unsigned number in the file, or 0 ("max", missing, unreadable). */
static uint64_t read_number(const char *path)
{
    FILE *f = fopen(path, "r");
    unsigned long long v = 0;
    if (f == NULL)
        return 0;
    if (fscanf(f, "%llu", &v) != 1)
        v = 0;
    fclose(f);
    return (uint64_t)v;
}

/* MemAvailable in bytes, or 0. */
static uint64_t mem_available(void)
{
    char line[256];
    unsigned long long kb = 0;
    FILE *f = fopen("/proc/meminfo", "r");
    if (f == NULL)
        return 0;
    while (fgets(line, sizeof(line), f) != NULL)
        if (sscanf(line, "MemAvailable: %llu kB", &kb) == 1)
            break;
    fclose(f);
    return (uint64_t)kb * 1024u;
}

/* The folder of this process's cgroup under root for the controller
   whose /proc/self/cgroup line starts with prefix ("0::" for v2,
   a "N:memory:" line for v1), into out; 0 if there is none. */
static int cgroup_folder(const char *root, int v2, char *out, size_t size)
{
    char line[1024];
    FILE *f = fopen("/proc/self/cgroup", "r");
    int found = 0;
    if (f == NULL)
        return 0;
    while (!found && fgets(line, sizeof(line), f) != NULL) {
        char *path = NULL, *colon = strchr(line, ':');
        line[strcspn(line, "\n")] = '\0';
        if (colon == NULL)
            continue;
        if (v2 && strncmp(line, "0::", 3) == 0)
            path = line + 3;
        else if (!v2 && strncmp(colon, ":memory:", 8) == 0)
            path = colon + 8;
        if (path != NULL) {
            snprintf(out, size, "%s%s", root, path);
            found = 1;
        }
    }
    fclose(f);
    return found;
}

/* The cgroup's limit, read in the process's own cgroup and, where that
   is not visible (a container sees its cgroup as the root), at the root;
   0 for no limit. */
static uint64_t cgroup_limit(const char **which)
{
    static const struct {
        const char *root, *limit, *name;
        int v2;
    } kinds[] = {
        {"/sys/fs/cgroup", "memory.max", "the cgroup's memory.max", 1},
        {"/sys/fs/cgroup/memory", "memory.limit_in_bytes", "the cgroup's memory.limit_in_bytes",
         0},
    };
    size_t k;
    for (k = 0; k < sizeof(kinds) / sizeof(kinds[0]); k++) {
        char dir[2048], path[2200];
        uint64_t limit = 0;
        int tries;
        for (tries = 0; tries < 2 && limit == 0; tries++) {
            if (tries == 0 && !cgroup_folder(kinds[k].root, kinds[k].v2, dir, sizeof(dir)))
                continue;
            if (tries == 1)
                snprintf(dir, sizeof(dir), "%s", kinds[k].root);
            snprintf(path, sizeof(path), "%s/%s", dir, kinds[k].limit);
            limit = read_number(path);
        }
        /* v1 says "no limit" with a number near 2^63 */
        if (limit == 0 || limit >= (1ull << 62))
            continue;
        *which = kinds[k].name;
        return limit;
    }
    return 0;
}

uint64_t memory_room(const char **which)
{
    const char *cg_name = NULL;
    const uint64_t avail = mem_available(), cg = cgroup_limit(&cg_name);
    *which = "no limit known";
    if (cg != 0 && (avail == 0 || cg < avail)) {
        *which = cg_name;
        return cg;
    }
    if (avail != 0)
        *which = "MemAvailable in /proc/meminfo";
    return avail;
}
