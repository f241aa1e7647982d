/* Receives the variadic FMI 2.0 logger call, formats the message, and hands a plain string
 * to a non-variadic sink. The componentEnvironment given to the FMU must point to a
 * struct fmi2_log_sink. Stable Rust cannot define a C-variadic function; this shim is the
 * one place where formatting happens. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_sink_fn)(void *ctx, const char *instance, int status, const char *category,
                             const char *message);

struct fmi2_log_sink {
    fmi2_sink_fn sink;
    void *ctx;
};

void fmi2_logger_shim(void *env, const char *instance, int status, const char *category,
                      const char *format, ...) {
    struct fmi2_log_sink *s = (struct fmi2_log_sink *)env;
    char stack[1024];
    char *buf = stack;
    va_list args;
    int n;
    if (s == NULL || s->sink == NULL) return;
    if (format == NULL) format = "";
    va_start(args, format);
    n = vsnprintf(stack, sizeof stack, format, args);
    va_end(args);
    if (n >= (int)sizeof stack) {
        buf = (char *)malloc((size_t)n + 1);
        if (buf == NULL) {
            buf = stack;
        } else {
            va_start(args, format);
            vsnprintf(buf, (size_t)n + 1, format, args);
            va_end(args);
        }
    }
    if (n < 0) stack[0] = '\0';
    s->sink(s->ctx, instance, status, category, buf);
    if (buf != stack) free(buf);
}
