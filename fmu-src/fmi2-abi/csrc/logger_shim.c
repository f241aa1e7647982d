/* Receives the variadic FMI loggers' calls, formats the message, and hands a plain string
 * to a non-variadic sink. For FMI 2.0 the componentEnvironment given to the FMU must point
 * to a struct fmi2_log_sink; FMI 1.0's logger gets no environment, only the calling
 * component, and goes to the sink set with fmi1_set_sink, which finds the instance by
 * that component. Stable Rust cannot define a C-variadic function; these shims are the one
 * place where formatting happens. */
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_sink_fn)(void *ctx, const char *instance, int status, const char *category,
                             const char *message);

struct fmi2_log_sink {
    fmi2_sink_fn sink;
    void *ctx;
};

/* Formats into `stack` or, for a longer message, a buffer the caller frees (differs from
 * `stack`); an encoding error gives the empty string. */
static char *format_message(char *stack, size_t size, const char *format, va_list args) {
    va_list again;
    char *buf = stack;
    int n;
    if (format == NULL) format = "";
    va_copy(again, args);
    n = vsnprintf(stack, size, format, args);
    if (n >= (int)size) {
        buf = (char *)malloc((size_t)n + 1);
        if (buf == NULL) {
            buf = stack;
        } else {
            vsnprintf(buf, (size_t)n + 1, format, again);
        }
    }
    va_end(again);
    if (n < 0) stack[0] = '\0';
    return buf;
}

void fmi2_logger_shim(void *env, const char *instance, int status, const char *category,
                      const char *format, ...) {
    struct fmi2_log_sink *s = (struct fmi2_log_sink *)env;
    char stack[1024];
    char *buf;
    va_list args;
    if (s == NULL || s->sink == NULL) return;
    va_start(args, format);
    buf = format_message(stack, sizeof stack, format, args);
    va_end(args);
    s->sink(s->ctx, instance, status, category, buf);
    if (buf != stack) free(buf);
}

typedef void (*fmi1_sink_fn)(void *component, const char *instance, int status,
                             const char *category, const char *message);

static _Atomic(fmi1_sink_fn) fmi1_sink;

void fmi1_set_sink(fmi1_sink_fn sink) { atomic_store(&fmi1_sink, sink); }

void fmi1_logger_shim(void *component, const char *instance, int status, const char *category,
                      const char *format, ...) {
    fmi1_sink_fn sink = atomic_load(&fmi1_sink);
    char stack[1024];
    char *buf;
    va_list args;
    if (sink == NULL) return;
    va_start(args, format);
    buf = format_message(stack, sizeof stack, format, args);
    va_end(args);
    sink(component, instance, status, category, buf);
    if (buf != stack) free(buf);
}
