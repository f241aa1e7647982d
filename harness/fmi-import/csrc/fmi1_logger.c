/* The FMI 1.0 logger: receives the FMU's variadic call, formats the message and hands a
 * plain string to the sink the master set with fmi1_set_sink. FMI 1.0 gives the logger no
 * environment pointer, only the calling component, so the sink finds the instance's log by
 * that component. Stable Rust cannot define a C-variadic function; formatting happens here
 * only. */
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi1_sink_fn)(void *component, const char *instance, int status,
                             const char *category, const char *message);

static _Atomic(fmi1_sink_fn) the_sink;

void fmi1_set_sink(fmi1_sink_fn sink) { atomic_store(&the_sink, sink); }

void fmi1_logger_shim(void *component, const char *instance, int status, const char *category,
                      const char *format, ...) {
    fmi1_sink_fn sink = atomic_load(&the_sink);
    char stack[1024];
    char *buf = stack;
    va_list args;
    int n;
    if (sink == NULL) return;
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
    sink(component, instance, status, category, buf);
    if (buf != stack) free(buf);
}
