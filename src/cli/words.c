/* words.c - words of a command line: joining them again. */
#include <stdio.h>
#include <string.h>
#include "cli.h"

void join_words(char *buf, size_t n, int count, char **words)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < count && len < n; i++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? " " : "", words[i]);
}
