/* gnuplot.c - the gnuplot process: fork/exec with three pipes, and a
 * handshake so that every plot's errors are known before the prompt
 * returns.  After the caller's commands we send
 *     print "<mark>"            (gnuplot's print goes to stderr)
 *     set print "-"; print "<mark>"; set print
 * and read both pipes until each has shown the mark: what came before it
 * on stderr are gnuplot's messages, on stdout its text output.  Writing and
 * reading share one poll loop and one deadline: a gnuplot that stops
 * reading cannot block us (its input pipe holds only 64 KB), and one that
 * writes much cannot either (we read while we write). */
#define _GNU_SOURCE /* strcasestr, memmem */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "dmf/clock.h"
#include "dmf/plot.h"

#define MARK "__dymoflaps_sync__"

struct dmf_gnuplot {
    pid_t pid;
    int in_fd;      /* gnuplot's stdin */
    int out_fd;     /* its stdout */
    int err_fd;     /* its stderr */
    unsigned serial;
    int stuck;      /* it missed a deadline: what it will read next is unknown */
};

int dmf_gp_find(const char *exe, char *path, size_t n)
{
    if (strchr(exe, '/')) {
        snprintf(path, n, "%s", exe);
        struct stat sb;
        return stat(exe, &sb) == 0 && S_ISREG(sb.st_mode) && access(exe, X_OK) == 0;
    }
    const char *p = getenv("PATH");
    if (!p) p = "/usr/bin:/bin";
    while (*p) {
        const char *colon = strchr(p, ':');
        size_t len = colon ? (size_t)(colon - p) : strlen(p);
        snprintf(path, n, "%.*s/%s", (int)len, p, exe);
        struct stat sb;
        if (stat(path, &sb) == 0 && S_ISREG(sb.st_mode) && access(path, X_OK) == 0) return 1;
        p += len + (colon ? 1 : 0);
    }
    return 0;
}

/* Why exe cannot be run: a directory, not executable, or not there. */
static void not_runnable(const char *exe, char *err, size_t n)
{
    struct stat sb;
    const char *fix = "install it (apt-get install gnuplot-nox) or `set plot.gnuplot PATH`";
    if (!strchr(exe, '/')) snprintf(err, n, "gnuplot not found as '%s' on PATH: %s", exe, fix);
    else if (stat(exe, &sb) != 0) snprintf(err, n, "gnuplot not found as '%s': %s", exe, fix);
    else if (S_ISDIR(sb.st_mode)) snprintf(err, n, "plot.gnuplot '%s' is a directory, not a program", exe);
    else snprintf(err, n, "plot.gnuplot '%s' is not executable (chmod +x, or another PATH)", exe);
}

dmf_gnuplot *dmf_gp_start(const char *exe, char *err, size_t n)
{
    char path[1024];
    if (!dmf_gp_find(exe, path, sizeof path)) {
        not_runnable(exe, err, n);
        return NULL;
    }
    int in[2], out[2], er[2];
    if (pipe(in) != 0) goto pipe_failed;
    if (pipe(out) != 0) { close(in[0]); close(in[1]); goto pipe_failed; }
    if (pipe(er) != 0) { close(in[0]); close(in[1]); close(out[0]); close(out[1]); goto pipe_failed; }
    dmf_gnuplot *gp = calloc(1, sizeof *gp);
    pid_t pid = gp ? fork() : -1;
    if (pid < 0) {
        int e = gp ? errno : ENOMEM;
        free(gp);
        close(in[0]); close(in[1]); close(out[0]); close(out[1]); close(er[0]); close(er[1]);
        errno = e;
        goto pipe_failed;
    }
    if (pid == 0) {
        dup2(in[0], 0); dup2(out[1], 1); dup2(er[1], 2);
        close(in[0]); close(in[1]); close(out[0]); close(out[1]); close(er[0]); close(er[1]);
        setpgid(0, 0); /* Ctrl-C at our prompt is not gnuplot's */
        execl(path, path, (char *)NULL);
        _exit(127);
    }
    close(in[0]); close(out[1]); close(er[1]);
    /* Non-blocking: every wait is a poll with the deadline. */
    int ours[3] = {in[1], out[0], er[0]};
    for (int i = 0; i < 3; i++) {
        fcntl(ours[i], F_SETFD, FD_CLOEXEC);
        fcntl(ours[i], F_SETFL, fcntl(ours[i], F_GETFL) | O_NONBLOCK);
    }
    gp->pid = pid;
    gp->in_fd = in[1];
    gp->out_fd = out[0];
    gp->err_fd = er[0];
    return gp;
pipe_failed:
    snprintf(err, n, "cannot start gnuplot: %s", strerror(errno));
    return NULL;
}

/* Has pid exited within ms milliseconds? */
static int reaped(pid_t pid, int ms)
{
    for (int i = 0; i <= ms / 10; i++) {
        if (waitpid(pid, NULL, WNOHANG) != 0) return 1;
        struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    return 0;
}

void dmf_gp_stop(dmf_gnuplot *gp)
{
    if (!gp) return;
    /* A stuck gnuplot may be in the middle of a datablock: quit would be data. */
    if (!gp->stuck && write(gp->in_fd, "\nquit\n", 6) < 0) { /* gone already: reaped below */ }
    close(gp->in_fd);
    close(gp->out_fd);
    close(gp->err_fd);
    /* Give it a moment to exit by itself (a window may hold it), then insist. */
    if (!reaped(gp->pid, gp->stuck ? 0 : 200)) {
        kill(gp->pid, SIGTERM);
        if (!reaped(gp->pid, 1000)) {
            kill(gp->pid, SIGKILL);
            waitpid(gp->pid, NULL, 0);
        }
    }
    free(gp);
}

int dmf_gp_alive(dmf_gnuplot *gp) { return gp && !gp->stuck && waitpid(gp->pid, NULL, WNOHANG) == 0; }

/* What arrives on fd, up to a line equal to mark. */
typedef struct {
    char *buf;
    size_t len, cap;
    int done;
} channel;

/* Read what is there; -1 at end of file or error.  The output may be binary
 * (a PNG when gnuplot could not open the output file): the mark is searched
 * by length, and only where it can be new. */
static int channel_read(int fd, channel *c, const char *mark)
{
    char tmp[4096];
    ssize_t r = read(fd, tmp, sizeof tmp);
    if (r < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    if (r <= 0) return -1;
    if (c->len + (size_t)r + 1 > c->cap) {
        size_t cap = (c->cap ? c->cap * 2 : 8192) + (size_t)r;
        char *b = realloc(c->buf, cap);
        if (!b) return -1;
        c->buf = b;
        c->cap = cap;
    }
    size_t mlen = strlen(mark), from = c->len > mlen ? c->len - mlen : 0;
    memcpy(c->buf + c->len, tmp, (size_t)r);
    c->len += (size_t)r;
    c->buf[c->len] = '\0';
    char *m = memmem(c->buf + from, c->len - from, mark, mlen);
    if (m) {
        c->done = 1;
        *m = '\0';
        c->len = (size_t)(m - c->buf);
    }
    return 0;
}

/* Throw away what a previous plot left unread (a late newline, or output
 * after a deadline), so that it is not taken for this plot's. */
static void drain(int fd)
{
    char tmp[4096];
    while (read(fd, tmp, sizeof tmp) > 0) {}
}

/* gnuplot's message: the line that says what is wrong (it also echoes the
 * offending command and a caret line). */
static void first_message(const char *text, char *err, size_t n)
{
    const char *best = NULL;
    for (const char *line = text; *line;) {
        const char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) : strlen(line);
        char one[512];
        snprintf(one, sizeof one, "%.*s", (int)(len < sizeof one ? len : sizeof one - 1), line);
        const char *at = strstr(one, "line ");
        int is_loc = at && strchr(at, ':') && strncmp(one, "gnuplot>", 8) != 0;
        if (is_loc || (!best && len > 0 && !memchr(line, '^', len))) {
            best = line;
            if (is_loc) break;
        }
        line += len + (end ? 1 : 0);
        if (!end) break;
    }
    if (!best) best = text;
    const char *end = strchr(best, '\n');
    size_t len = end ? (size_t)(end - best) : strlen(best);
    while (len && (*best == ' ' || *best == '\t')) { best++; len--; }
    /* A file gnuplot could not open: it says why on a line of its own. */
    const char *why = strstr(text, "system error: ");
    size_t wlen = why ? strcspn(why += 14, "\n") : 0;
    char msg[512];
    snprintf(msg, sizeof msg, "%.*s%s%.*s%s", (int)len, best, why ? " (" : "", (int)wlen, why ? why : "",
             why ? ")" : "");
    /* It pads some messages to its caret's column: one blank is enough. */
    char *to = msg;
    for (const char *c = msg; *c; c++)
        if (!(*c == ' ' && to > msg && to[-1] == ' ')) *to++ = *c;
    *to = '\0';
    snprintf(err, n, "gnuplot: %s", msg);
}


/* After gnuplot died: the rest of what it said, briefly. */
static void finish_reading(int fd, channel *c, const char *mark)
{
    struct pollfd pf = {fd, POLLIN, 0};
    while (!c->done && poll(&pf, 1, 100) > 0 && channel_read(fd, c, mark) == 0) {}
}

int dmf_gp_run(dmf_gnuplot *gp, const char *script, size_t script_len, FILE *out, double timeout_s,
               char *err, size_t n)
{
    char mark[64], tail[256];
    snprintf(mark, sizeof mark, MARK "%u", ++gp->serial);
    int tail_len = snprintf(tail, sizeof tail, "\nprint \"%s\"\nset print \"-\"\nprint \"%s\"\nset print\n",
                            mark, mark);
    const char *part[2] = {script, tail};
    size_t unsent[2] = {script_len, (size_t)tail_len};
    int k_part = 0;
    drain(gp->out_fd);
    drain(gp->err_fd);
    channel co = {0}, ce = {0};
    err[0] = '\0';
    double deadline = dmf_clock_seconds() + timeout_s;
    int rc = 0;
    while (!(co.done && ce.done)) {
        while (k_part < 2 && unsent[k_part] == 0) k_part++;
        /* A negative fd is left out: a finished channel must not wake us. */
        struct pollfd pf[3] = {{k_part < 2 ? gp->in_fd : -1, POLLOUT, 0},
                               {co.done ? -1 : gp->out_fd, POLLIN, 0},
                               {ce.done ? -1 : gp->err_fd, POLLIN, 0}};
        double left = deadline - dmf_clock_seconds();
        if (left <= 0) {
            if (k_part < 2)
                snprintf(err, n, "gnuplot did not read the plot within %g s; stopped it: the next plot "
                         "starts a fresh one", timeout_s);
            else
                snprintf(err, n, "gnuplot did not answer within %g s; stopped it: the next plot starts a "
                         "fresh one", timeout_s);
            gp->stuck = 1;
            rc = -1;
            break;
        }
        int k = poll(pf, 3, (int)(left * 1000) + 1);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) { snprintf(err, n, "poll: %s", strerror(errno)); rc = -1; break; }
        int dead = 0;
        if (pf[0].revents) {
            ssize_t w = write(gp->in_fd, part[k_part], unsent[k_part]);
            if (w > 0) {
                part[k_part] += w;
                unsent[k_part] -= (size_t)w;
            } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
                dead = 1; /* EPIPE: it exited; its stderr may say why */
            }
        }
        if (pf[1].revents && channel_read(gp->out_fd, &co, mark) != 0) dead = 1;
        if (pf[2].revents && channel_read(gp->err_fd, &ce, mark) != 0) dead = 1;
        if (dead) {
            finish_reading(gp->err_fd, &ce, mark);
            if (ce.len) first_message(ce.buf, err, n);
            else snprintf(err, n, "gnuplot exited unexpectedly; the next plot starts it again");
            gp->stuck = 1;
            rc = ce.len || co.len ? -1 : -2; /* -2: it died without a word (killed before this plot?) */
            break;
        }
    }
    if (out && co.len) {
        size_t skip = co.buf[0] == '\n' ? 1 : 0; /* the previous mark's late newline */
        fwrite(co.buf + skip, 1, co.len - skip, out);
    }
    /* Anything on stderr before the mark is an error, unless every line of
     * it is a warning (e.g. non-positive values on a log axis): then 1. */
    /* The newline after the previous mark may arrive late: blank is nothing. */
    if (rc == 0 && ce.len && ce.buf[strspn(ce.buf, " \t\r\n")] == '\0') ce.len = 0;
    if (rc == 0 && ce.len) {
        int only_warnings = 1;
        const char *warning = NULL;
        for (char *line = ce.buf; *line;) {
            char *end = strchr(line, '\n');
            if (end) *end = '\0';
            if (line[strspn(line, " \t")]) {
                if (!strcasestr(line, "warning:")) only_warnings = 0;
                else if (!warning) warning = line + strspn(line, " \t");
            }
            if (!end) break;
            *end = '\n';
            line = end + 1;
        }
        if (only_warnings) {
            snprintf(err, n, "gnuplot: %.400s", warning ? warning : "warning");
            rc = 1;
        } else {
            first_message(ce.buf, err, n);
            rc = -1;
        }
    }
    free(co.buf);
    free(ce.buf);
    return rc;
}
