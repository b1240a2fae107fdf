/* gnuplot.c - the gnuplot process: fork/exec with three pipes, and a
 * handshake so that every plot's errors are known before the prompt
 * returns.  After the caller's commands we send
 *     print "<mark>"            (gnuplot's print goes to stderr)
 *     set print "-"; print "<mark>"; set print
 * and read both pipes until each has shown the mark: what came before it
 * on stderr are gnuplot's messages, on stdout its text output. */
#define _GNU_SOURCE /* strcasestr */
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
    FILE *in;       /* gnuplot's stdin */
    int out_fd;     /* its stdout */
    int err_fd;     /* its stderr */
    unsigned serial;
};

int dmf_gp_find(const char *exe, char *path, size_t n)
{
    if (strchr(exe, '/')) {
        snprintf(path, n, "%s", exe);
        return access(exe, X_OK) == 0;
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

dmf_gnuplot *dmf_gp_start(const char *exe, char *err, size_t n)
{
    char path[1024];
    if (!dmf_gp_find(exe, path, sizeof path)) {
        snprintf(err, n, "gnuplot not found as '%s': install it (apt-get install gnuplot-nox) "
                 "or `set plot.gnuplot PATH`", exe);
        return NULL;
    }
    int in[2], out[2], er[2];
    if (pipe(in) != 0) goto pipe_failed;
    if (pipe(out) != 0) { close(in[0]); close(in[1]); goto pipe_failed; }
    if (pipe(er) != 0) { close(in[0]); close(in[1]); close(out[0]); close(out[1]); goto pipe_failed; }
    pid_t pid = fork();
    if (pid < 0) {
        close(in[0]); close(in[1]); close(out[0]); close(out[1]); close(er[0]); close(er[1]);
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
    fcntl(in[1], F_SETFD, FD_CLOEXEC);
    fcntl(out[0], F_SETFD, FD_CLOEXEC);
    fcntl(er[0], F_SETFD, FD_CLOEXEC);
    dmf_gnuplot *gp = calloc(1, sizeof *gp);
    if (!gp || !(gp->in = fdopen(in[1], "w"))) {
        free(gp);
        close(in[1]); close(out[0]); close(er[0]);
        kill(pid, SIGKILL);
        waitpid(pid, NULL, 0);
        snprintf(err, n, "out of memory starting gnuplot");
        return NULL;
    }
    gp->pid = pid;
    gp->out_fd = out[0];
    gp->err_fd = er[0];
    return gp;
pipe_failed:
    snprintf(err, n, "cannot start gnuplot: %s", strerror(errno));
    return NULL;
}

void dmf_gp_stop(dmf_gnuplot *gp)
{
    if (!gp) return;
    if (gp->in) {
        fputs("\nquit\n", gp->in);
        fclose(gp->in);
    }
    close(gp->out_fd);
    close(gp->err_fd);
    /* Give it a moment to exit by itself (a window may hold it), then insist. */
    for (int i = 0; i < 20; i++) {
        if (waitpid(gp->pid, NULL, WNOHANG) == gp->pid) { free(gp); return; }
        struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    kill(gp->pid, SIGTERM);
    waitpid(gp->pid, NULL, 0);
    free(gp);
}

int dmf_gp_alive(dmf_gnuplot *gp) { return gp && waitpid(gp->pid, NULL, WNOHANG) == 0; }

FILE *dmf_gp_stream(dmf_gnuplot *gp) { return gp->in; }

/* Append what arrives on fd to buf until a line equal to mark. */
typedef struct {
    char *buf;
    size_t len, cap;
    int done;
} channel;

static int channel_read(int fd, channel *c, const char *mark)
{
    char tmp[4096];
    ssize_t r = read(fd, tmp, sizeof tmp);
    if (r <= 0) return -1;
    if (c->len + (size_t)r + 1 > c->cap) {
        size_t cap = (c->cap ? c->cap * 2 : 8192) + (size_t)r;
        char *b = realloc(c->buf, cap);
        if (!b) return -1;
        c->buf = b;
        c->cap = cap;
    }
    memcpy(c->buf + c->len, tmp, (size_t)r);
    c->len += (size_t)r;
    c->buf[c->len] = '\0';
    char *m = strstr(c->buf, mark);
    if (m) {
        c->done = 1;
        *m = '\0';
        c->len = (size_t)(m - c->buf);
    }
    return 0;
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
    snprintf(err, n, "gnuplot: %.*s", (int)len, best);
}

int dmf_gp_sync(dmf_gnuplot *gp, FILE *out, double timeout_s, char *err, size_t n)
{
    char mark[64];
    snprintf(mark, sizeof mark, MARK "%u", ++gp->serial);
    fprintf(gp->in, "\nprint \"%s\"\nset print \"-\"\nprint \"%s\"\nset print\n", mark, mark);
    if (fflush(gp->in) != 0) {
        snprintf(err, n, "gnuplot is not running (%s); the next plot starts it again",
                 strerror(errno));
        return -1;
    }
    channel co = {0}, ce = {0};
    err[0] = '\0';
    double deadline = dmf_clock_seconds() + timeout_s;
    int rc = 0;
    while (!(co.done && ce.done)) {
        struct pollfd pf[2] = {{gp->out_fd, POLLIN, 0}, {gp->err_fd, POLLIN, 0}};
        double left = deadline - dmf_clock_seconds();
        if (left <= 0) {
            snprintf(err, n, "gnuplot did not answer within %.0f s", timeout_s);
            rc = -1;
            break;
        }
        int k = poll(pf, 2, (int)(left * 1000) + 1);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) { snprintf(err, n, "poll: %s", strerror(errno)); rc = -1; break; }
        int dead = 0;
        if (!co.done && (pf[0].revents & (POLLIN | POLLHUP)) && channel_read(gp->out_fd, &co, mark) != 0) dead = 1;
        if (!ce.done && (pf[1].revents & (POLLIN | POLLHUP)) && channel_read(gp->err_fd, &ce, mark) != 0) dead = 1;
        if (dead) {
            if (ce.len) first_message(ce.buf, err, n);
            else snprintf(err, n, "gnuplot exited unexpectedly; the next plot starts it again");
            rc = -1;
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
