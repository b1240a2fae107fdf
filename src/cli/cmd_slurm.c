/* cmd_slurm.c - `sweep ... slurm DIR [submit]` and `sweep status ID`: a
 * sweep as a Slurm job array (one task per point, or per chunk of points),
 * each task storing its points in a part file of its own, and a merge job
 * after the array that merges the parts into DIR/sweep.db.  No scheduler
 * of our own: Slurm runs the tasks, `db merge` joins what comes back. */
#include <errno.h>
#include <fcntl.h>
#include <glob.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cli.h"

/* Words that go into a shell script and a -c line unchanged. */
static int plain_path(const char *s) { return strpbrk(s, " \t\n\"'$`\\;#*?[]") == NULL; }

static int random_uuid(char *buf, size_t n)
{
    unsigned char b[16];
    int fd = open("/dev/urandom", O_RDONLY);
    ssize_t got = fd >= 0 ? read(fd, b, sizeof b) : -1;
    if (fd >= 0) close(fd);
    if (got != (ssize_t)sizeof b || n < 33) return -1;
    for (int i = 0; i < 16; i++) snprintf(buf + 2 * i, 3, "%02x", b[i]);
    return 0;
}

/* DIR made (or empty of a sweep) and absolute, into abs. */
static int prepare_dir(dmf_session *S, const char *dir, char *abs)
{
    if (!plain_path(dir))
        return cli_error(S, "sweep: slurm '%.200s': the directory's path goes into job scripts: no blanks, "
                         "quotes or shell characters", dir), -1;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return cli_error(S, "sweep: slurm %.200s: cannot make the directory: %s", dir, strerror(errno)), -1;
    if (!realpath(dir, abs)) return cli_error(S, "sweep: slurm %.200s: %s", dir, strerror(errno)), -1;
    struct stat sb;
    if (stat(abs, &sb) != 0 || !S_ISDIR(sb.st_mode)) return cli_error(S, "sweep: slurm %.200s is not a directory", dir), -1;
    char probe[PATH_MAX + 32];
    snprintf(probe, sizeof probe, "%s/sweep.sbatch", abs);
    if (access(probe, F_OK) == 0)
        return cli_error(S, "sweep: slurm %.200s already holds a sweep (sweep.sbatch): use another directory", dir), -1;
    return 0;
}

/* A Slurm time from seconds: whole minutes. */
static void slurm_minutes(double seconds, char *buf, size_t n) { snprintf(buf, n, "%.0f", ceil(seconds / 60)); }

static FILE *open_in(dmf_session *S, const char *dir, const char *name, char *path, size_t n)
{
    snprintf(path, n, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) cli_error(S, "sweep: cannot write %s: %s", path, strerror(errno));
    return f;
}

static int close_checked(dmf_session *S, FILE *f, const char *path)
{
    if (ferror(f) | (fclose(f) != 0)) return cli_error(S, "sweep: cannot write %s: %s", path, strerror(errno)), -1;
    return 0;
}

/* The #SBATCH lines every job of the sweep shares. */
static void common_lines(FILE *f, const dmf_settings *s)
{
    if (strcmp(s->slurm_partition, "default") != 0) fprintf(f, "#SBATCH --partition=%s\n", s->slurm_partition);
    if (strcmp(s->slurm_account, "default") != 0) fprintf(f, "#SBATCH --account=%s\n", s->slurm_account);
}

static int write_scripts(dmf_session *S, const char *dir, const char *exe, const char *uuid, const char *task_words,
                         long npoints, const dmf_slurm_plan *plan, const dmf_settings *set)
{
    char path[PATH_MAX + 64], time[DMF_TEXT_MAX];
    FILE *f = open_in(S, dir, "session.dmf", path, sizeof path);
    if (!f) return -1;
    int rc = dmf_ws_write_session(&S->ws, f, S->err, sizeof S->err);
    if (close_checked(S, f, path) != 0 || rc != 0) return -1;
    if (!strcmp(set->slurm_time, "auto")) slurm_minutes(plan->seconds, time, sizeof time);
    else snprintf(time, sizeof time, "%s", set->slurm_time);
    char trim_note[64] = "";
    if (plan->trim_cost > 0) snprintf(trim_note, sizeof trim_note, " and %.3g s for its trim", plan->trim_cost);
    if (!(f = open_in(S, dir, "sweep.sbatch", path, sizeof path))) return -1;
    fprintf(f, "#!/bin/sh\n"
            "# dymoflaps sweep %s: %ld points in %ld array tasks of up to %ld each, written by\n"
            "# `sweep ... slurm DIR`.  Task K stores its points in part-K.db; merge.sbatch merges\n"
            "# the parts into sweep.db.  --time: %.3g s per step here (one thread) x %ld steps a\n"
            "# point%s, three times over, and a minute to start (slurm.time overrides it).\n"
            "#SBATCH --job-name=dmf-sweep\n#SBATCH --array=1-%ld\n#SBATCH --cpus-per-task=%ld\n"
            "#SBATCH --time=%s\n#SBATCH --mem=%ldM\n#SBATCH --output=%s/task-%%a.log\n",
            uuid, npoints, plan->tasks, plan->per_task, plan->step_cost, plan->max_steps, trim_note, plan->tasks,
            plan->cpus, time, plan->mem_mb, dir);
    common_lines(f, set);
    fprintf(f, "first=$(( (SLURM_ARRAY_TASK_ID - 1) * %ld + 1 ))\nlast=$(( first + %ld - 1 ))\n"
            "[ \"$last\" -le %ld ] || last=%ld\n"
            "exec %s -q --db %s/part-$SLURM_ARRAY_TASK_ID.db %s/session.dmf \\\n"
            "    -c \"%s uuid %s jobs ${SLURM_CPUS_PER_TASK:-1} points $first-$last\"\n",
            plan->per_task, plan->per_task, npoints, npoints, exe, dir, dir, task_words, uuid);
    if (close_checked(S, f, path) != 0) return -1;
    if (!(f = open_in(S, dir, "merge.sbatch", path, sizeof path))) return -1;
    fprintf(f, "#!/bin/sh\n# Merges the part files of the tasks of sweep.sbatch into sweep.db (run it after\n"
            "# them: sbatch --dependency=afterany:ARRAYJOB merge.sbatch).\n"
            "#SBATCH --job-name=dmf-merge\n#SBATCH --time=30\n#SBATCH --output=%s/merge.log\n", dir);
    common_lines(f, set);
    fprintf(f, "cd %s || exit 1\nset -- part-*.db\n[ -e \"$1\" ] || { echo \"no part files in %s\" >&2; exit 1; }\n"
            "exec %s --db %s/sweep.db -c \"db merge $*\"\n", dir, dir, exe, dir);
    return close_checked(S, f, path);
}

/* Run argv, its output (and errors) into out; 0, or -1 with its first line in S->err. */
static int run_tool(dmf_session *S, char *const argv[], char *out, size_t n)
{
    int fds[2];
    if (pipe(fds) != 0) return cli_error(S, "sweep: pipe: %s", strerror(errno)), -1;
    pid_t pid = fork();
    if (pid < 0) return close(fds[0]), close(fds[1]), cli_error(S, "sweep: fork: %s", strerror(errno)), -1;
    if (pid == 0) {
        dup2(fds[1], 1);
        dup2(fds[1], 2);
        close(fds[0]);
        close(fds[1]);
        execvp(argv[0], argv);
        dprintf(1, "cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fds[1]);
    size_t len = 0;
    ssize_t got;
    while (len + 1 < n && (got = read(fds[0], out + len, n - 1 - len)) > 0) len += (size_t)got;
    out[len] = '\0';
    char sink[256];
    while (read(fds[0], sink, sizeof sink) > 0) {}
    close(fds[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
    return cli_error(S, "sweep: %s failed: %.*s", argv[0], (int)strcspn(out, "\n"), out[0] ? out : "no message"), -1;
}

static int submit_jobs(dmf_session *S, const char *dir, char *jobs, size_t n)
{
    char array[64], merge[64], script[PATH_MAX + 32], dep[96];
    snprintf(script, sizeof script, "%s/sweep.sbatch", dir);
    if (run_tool(S, (char *[]){"sbatch", "--parsable", script, NULL}, array, sizeof array) != 0) return -1;
    array[strcspn(array, ";\n")] = '\0'; /* "ID;CLUSTER" on a federation */
    snprintf(script, sizeof script, "%s/merge.sbatch", dir);
    snprintf(dep, sizeof dep, "--dependency=afterany:%s", array);
    if (run_tool(S, (char *[]){"sbatch", "--parsable", dep, script, NULL}, merge, sizeof merge) != 0) return -1;
    merge[strcspn(merge, ";\n")] = '\0';
    snprintf(jobs, n, "%s,%s", array, merge);
    return 0;
}

int sweep_slurm(dmf_session *S, const dmf_sweep_spec *spec, const dmf_sweep_record *rec, const char *task_words,
                const dmf_settings *set, const char *dir, int submit)
{
    char abs[PATH_MAX], exe[PATH_MAX], why[512];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return cli_error(S, "sweep: cannot find this program's path (/proc/self/exe) for the job scripts");
    exe[len] = '\0';
    if (!plain_path(exe)) return cli_error(S, "sweep: slurm: this program's path '%.200s' has blanks or shell characters", exe);
    if (strpbrk(task_words, "\"$`\\"))
        return cli_error(S, "sweep: slurm: the sweep's words go into a job script: no \", $, ` or \\");
    if (strcmp(set->slurm_time, "auto") && strspn(set->slurm_time, "0123456789:-") != strlen(set->slurm_time))
        return cli_error(S, "sweep: slurm.time '%.60s' is not a Slurm time (MM, HH:MM:SS, D-HH:MM:SS) or auto",
                         set->slurm_time);
    if (!plain_path(set->slurm_partition) || !plain_path(set->slurm_account))
        return cli_error(S, "sweep: slurm.partition and slurm.account go into job scripts: no blanks or shell characters");
    if (prepare_dir(S, dir, abs) != 0) return CMD_ERROR;
    dmf_sweep_record r = *rec;
    if (!r.uuid[0] && random_uuid(r.uuid, sizeof r.uuid) != 0) return cli_error(S, "sweep: cannot read /dev/urandom");
    dmf_slurm_plan plan;
    if (dmf_slurm_plan_for(&S->ws, spec, r.run_time, r.trim, &plan, why, sizeof why) != 0) return cli_error(S, "sweep: %s", why);
    int64_t id;
    if (dmf_sweep_create(&S->ws, spec, &r, &id, S->err, sizeof S->err) != 0) return CMD_ERROR;
    if (dmf_store_sweep_slurm(S->ws.store, id, abs, "", S->err, sizeof S->err) != 0) return CMD_ERROR;
    if (write_scripts(S, abs, exe, r.uuid, task_words, spec->npoints, &plan, set) != 0) return CMD_ERROR;
    if (!submit) {
        printf("sweep %" PRId64 ": wrote %s/session.dmf, sweep.sbatch (%ld tasks of up to %ld points) and "
               "merge.sbatch; submit them with `sbatch sweep.sbatch`, then `sbatch --dependency=afterany:JOB "
               "merge.sbatch`\n", id, abs, plan.tasks, plan.per_task);
        return CMD_OK;
    }
    char jobs[160];
    if (submit_jobs(S, abs, jobs, sizeof jobs) != 0) return CMD_ERROR;
    if (dmf_store_sweep_slurm(S->ws.store, id, abs, jobs, S->err, sizeof S->err) != 0) return CMD_ERROR;
    char array[64];
    snprintf(array, sizeof array, "%.*s", (int)strcspn(jobs, ","), jobs);
    printf("sweep %" PRId64 ": submitted job array %s (%ld tasks) and merge job %s; `sweep status %" PRId64
           "` says how far it is, `db merge %s/sweep.db` brings the points here\n", id, array, plan.tasks,
           jobs + strlen(array) + 1, id, abs);
    return CMD_OK;
}

/* ---- sweep status ID --------------------------------------------------------- */

/* Tasks in squeue's %i: "12_3" one, "12_[2-4,7]" (and a "%N" throttle) several. */
static long tasks_in(const char *jobid)
{
    const char *open = strchr(jobid, '[');
    if (!open) return 1;
    long count = 0;
    for (const char *p = open + 1; *p && *p != ']' && *p != '%';) {
        char *end;
        long a = strtol(p, &end, 10), b = a;
        if (*end == '-') b = strtol(end + 1, &end, 10);
        count += b >= a ? b - a + 1 : 1;
        p = *end == ',' ? end + 1 : end;
        if (end == p && *p != ',') break;
    }
    return count;
}

static void queue_line(dmf_session *S, const char *jobs)
{
    char out[16384], keep[sizeof S->err];
    memcpy(keep, S->err, sizeof keep);
    int rc = run_tool(S, (char *[]){"squeue", "-h", "-j", (char *)jobs, "-o", "%i %T", NULL}, out, sizeof out);
    if (rc != 0 && !strstr(out, "Invalid job id")) printf("queue: %s\n", S->err + strlen("sweep: "));
    memcpy(S->err, keep, sizeof keep);
    if (rc != 0 && !strstr(out, "Invalid job id")) return;
    long running = 0, pending = 0, other = 0;
    if (rc != 0) out[0] = '\0'; /* no such job any more: ended */
    for (char *line = strtok(out, "\n"); line; line = strtok(NULL, "\n")) {
        char id[128], state[64];
        if (sscanf(line, "%127s %63s", id, state) != 2) continue;
        long k = tasks_in(id);
        if (!strcmp(state, "RUNNING")) running += k;
        else if (!strcmp(state, "PENDING")) pending += k;
        else other += k;
    }
    if (running + pending + other == 0) printf("queue: none of its jobs is in the queue (they have ended)\n");
    else printf("queue: %ld running, %ld pending, %ld other\n", running, pending, other);
}

/* Points done (not missing) and failed of sweep uuid in a database file; -1: none there. */
static int points_in(const char *path, const char *uuid, long *done, long *failed)
{
    dmf_store *st;
    char why[1024];
    int64_t id = 0;
    dmf_sweep_record rec;
    if (dmf_store_open(&st, path, why, sizeof why) != 0) return -1;
    int rc = dmf_store_sweep_by_uuid(st, uuid, &id, why, sizeof why) == 0 && id > 0 &&
             dmf_store_get_sweep(st, id, &rec, why, sizeof why) == 0 ? 0 : -1;
    dmf_store_close(st);
    if (rc != 0) return -1;
    *done = rec.points - rec.missing;
    *failed = rec.failed;
    return 0;
}

int sweep_status(dmf_session *S, int argc, char **argv)
{
    if (argc != 3) return cli_error(S, "usage: sweep status ID");
    char *end;
    long long id = strtoll(argv[2], &end, 10);
    if (*end || id <= 0) return cli_error(S, "'%.40s' is not a sweep id (a positive integer; `sweeps` lists them)", argv[2]);
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    dmf_sweep_record r;
    if (dmf_store_get_sweep(st, id, &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    printf("sweep %lld: %ld points, %ld done here (%ld failed), status %s\n", id, r.points, r.points - r.missing,
           r.failed, r.status);
    if (!r.slurm_dir[0]) return CMD_OK;
    printf("slurm: %s, %s\n", r.slurm_dir, r.slurm_jobs[0] ? r.slurm_jobs : "not submitted by dymoflaps");
    if (r.slurm_jobs[0]) queue_line(S, r.slurm_jobs);
    char pattern[PATH_MAX + 32];
    snprintf(pattern, sizeof pattern, "%s/part-*.db", r.slurm_dir);
    glob_t g;
    long done = 0, failed = 0, files = 0;
    if (glob(pattern, 0, NULL, &g) == 0) {
        for (size_t i = 0; i < g.gl_pathc; i++) {
            long d, f;
            if (points_in(g.gl_pathv[i], r.uuid, &d, &f) != 0) continue;
            done += d;
            failed += f;
            files++;
        }
        globfree(&g);
    }
    printf("parts: %ld of %ld points done (%ld failed) in %ld part files\n", done, r.points, failed, files);
    snprintf(pattern, sizeof pattern, "%s/sweep.db", r.slurm_dir);
    if (points_in(pattern, r.uuid, &done, &failed) == 0)
        printf("merged: %s holds %ld of %ld points done (%ld failed); `db merge %s` brings them here\n", pattern,
               done, r.points, failed, pattern);
    else
        printf("merged: not yet (%s)\n", pattern);
    return CMD_OK;
}
