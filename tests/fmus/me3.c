/* An FMI 3.0 Model Exchange test FMU, in plain C as an exporter's generated code is: the
 * bouncing ball of me2.c (h' = v, v' = -g; at the event indicator h's zero crossing going
 * down, v = -e v; at rest below vMin), through FMI 3.0's functions (fmi3UpdateDiscreteStates,
 * fmi3GetContinuousStateDerivatives, Float64 and Int32 getters with their value counts).
 * Built by `cargo xtask fmus` with tests/fmus/MeBall3.xml into target/test-fmu. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GUID
#error "GUID must be defined"
#endif

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef int32_t fmi3Int32;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

#define EXPORT __attribute__((visibility("default")))

enum { VR_TIME, VR_H, VR_DER_H, VR_V, VR_DER_V, VR_G, VR_E, VR_VMIN, VR_LAST, VR_BOUNCES, VR_Z, NVR };

typedef struct {
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    double r[NVR];
    int bounces, resting, initialized;
} Ball;

static fmi3Status fail(Ball *m, const char *fmt, unsigned vr) {
    char buf[256];
    snprintf(buf, sizeof buf, fmt, vr);
    if (m && m->log) m->log(m->env, fmi3Error, "logStatusError", buf);
    return fmi3Error;
}

static void derive(Ball *m) {
    m->r[VR_DER_H] = m->r[VR_V];
    m->r[VR_DER_V] = m->resting ? 0.0 : -m->r[VR_G];
    m->r[VR_Z] = m->resting ? 1.0 : m->r[VR_H];
    m->r[VR_BOUNCES] = m->bounces;
}

EXPORT const char *fmi3GetVersion(void) { return "3.0"; }
EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi3OK;
}

EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                                 fmi3Boolean visible, fmi3Boolean logging,
                                                 fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    Ball *m;
    (void)name; (void)resources; (void)visible; (void)logging;
    if (!token || strcmp(token, GUID) != 0) {
        if (log) log(env, fmi3Error, "logStatusError", "instantiation token mismatch");
        return NULL;
    }
    m = (Ball *)calloc(1, sizeof(Ball));
    if (!m) return NULL;
    m->env = env;
    m->log = log;
    m->r[VR_H] = 1.0;
    m->r[VR_G] = 9.81;
    m->r[VR_E] = 0.7;
    m->r[VR_VMIN] = 0.1;
    m->r[VR_LAST] = -1.0;
    derive(m);
    return m;
}

EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                                fmi3Boolean visible, fmi3Boolean logging, fmi3Boolean event_mode,
                                                fmi3Boolean early_return, const fmi3ValueReference required[],
                                                size_t n_required, fmi3InstanceEnvironment env,
                                                fmi3LogMessageCallback log, void *intermediate) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging; (void)event_mode;
    (void)early_return; (void)required; (void)n_required; (void)intermediate;
    if (log) log(env, fmi3Error, "logStatusError", "this FMU is Model Exchange only");
    return NULL;
}

EXPORT void fmi3FreeInstance(fmi3Instance c) { free(c); }

EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tol_defined, fmi3Float64 tol,
                                              fmi3Float64 start, fmi3Boolean stop_defined, fmi3Float64 stop) {
    Ball *m = (Ball *)c;
    (void)tol_defined; (void)tol; (void)stop_defined; (void)stop;
    m->r[VR_TIME] = start;
    return fmi3OK;
}

EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Ball *m = (Ball *)c;
    m->initialized = 1;
    derive(m);
    return fmi3OK;
}

EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c) { (void)c; return fmi3OK; }
EXPORT fmi3Status fmi3Terminate(fmi3Instance c) { (void)c; return fmi3OK; }
EXPORT fmi3Status fmi3Reset(fmi3Instance c) { (void)c; return fmi3Error; }

EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[], size_t nv) {
    Ball *m = (Ball *)c;
    size_t i;
    if (nv != nvr) return fail(m, "fmi3GetFloat64: %u values for as many scalars expected", (unsigned)nv);
    derive(m);
    for (i = 0; i < nvr; i++) {
        if (vr[i] >= NVR || vr[i] == VR_BOUNCES) return fail(m, "fmi3GetFloat64: no Float64 variable %u", vr[i]);
        v[i] = m->r[vr[i]];
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 v[],
                                 size_t nv) {
    Ball *m = (Ball *)c;
    size_t i;
    if (nv != nvr) return fail(m, "fmi3SetFloat64: %u values for as many scalars expected", (unsigned)nv);
    for (i = 0; i < nvr; i++) {
        if (vr[i] == VR_TIME || vr[i] >= VR_LAST) return fail(m, "fmi3SetFloat64: variable %u is not settable", vr[i]);
        m->r[vr[i]] = v[i];
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 v[], size_t nv) {
    Ball *m = (Ball *)c;
    size_t i;
    if (nv != nvr) return fmi3Error;
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_BOUNCES) return fail(m, "fmi3GetInt32: no Int32 variable %u", vr[i]);
        v[i] = m->bounces;
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *more, fmi3Boolean *terminate,
                                           fmi3Boolean *nominals, fmi3Boolean *values, fmi3Boolean *next_defined,
                                           fmi3Float64 *next) {
    Ball *m = (Ball *)c;
    *more = *terminate = *nominals = *values = *next_defined = false;
    *next = 0.0;
    if (m->initialized && !m->resting && m->r[VR_H] <= 0.0 && m->r[VR_V] < 0.0) {
        m->r[VR_H] = 0.0;
        m->r[VR_V] = -m->r[VR_E] * m->r[VR_V];
        m->bounces += 1;
        m->r[VR_LAST] = m->r[VR_TIME];
        if (m->r[VR_V] < m->r[VR_VMIN]) {
            m->r[VR_V] = 0.0;
            m->resting = 1;
        }
        *values = true;
    }
    derive(m);
    return fmi3OK;
}

EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { (void)c; return fmi3OK; }

EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean no_prior, fmi3Boolean *enter,
                                              fmi3Boolean *terminate) {
    (void)c; (void)no_prior;
    *enter = *terminate = false;
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t) {
    ((Ball *)c)->r[VR_TIME] = t;
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t n) {
    Ball *m = (Ball *)c;
    if (n != 2) return fail(m, "fmi3SetContinuousStates: %u states, not 2", (unsigned)n);
    m->r[VR_H] = x[0];
    m->r[VR_V] = x[1];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n) {
    Ball *m = (Ball *)c;
    if (n != 2) return fail(m, "fmi3GetContinuousStates: %u states, not 2", (unsigned)n);
    x[0] = m->r[VR_H];
    x[1] = m->r[VR_V];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t n) {
    Ball *m = (Ball *)c;
    if (n != 2) return fail(m, "fmi3GetContinuousStateDerivatives: %u states, not 2", (unsigned)n);
    derive(m);
    dx[0] = m->r[VR_DER_H];
    dx[1] = m->r[VR_DER_V];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t n) {
    Ball *m = (Ball *)c;
    if (n != 1) return fail(m, "fmi3GetEventIndicators: %u indicators, not 1", (unsigned)n);
    derive(m);
    z[0] = m->r[VR_Z];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n) {
    size_t i;
    (void)c;
    for (i = 0; i < n; i++) x[i] = 1.0;
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) {
    (void)c;
    *n = 1;
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) {
    (void)c;
    *n = 2;
    return fmi3OK;
}

/* What this FMU does not have: the other types, FMU states, derivatives, clocks,
 * Co-Simulation and Scheduled Execution. Each answers fmi3Error and reads no other
 * argument. */
#define UNSUPPORTED(name) \
    EXPORT fmi3Status name(fmi3Instance c) { return fail((Ball *)c, #name ": not supported by this FMU%u", 0); }
UNSUPPORTED(fmi3GetFloat32)
UNSUPPORTED(fmi3SetFloat32)
UNSUPPORTED(fmi3GetInt8)
UNSUPPORTED(fmi3SetInt8)
UNSUPPORTED(fmi3GetUInt8)
UNSUPPORTED(fmi3SetUInt8)
UNSUPPORTED(fmi3GetInt16)
UNSUPPORTED(fmi3SetInt16)
UNSUPPORTED(fmi3GetUInt16)
UNSUPPORTED(fmi3SetUInt16)
UNSUPPORTED(fmi3SetInt32)
UNSUPPORTED(fmi3GetUInt32)
UNSUPPORTED(fmi3SetUInt32)
UNSUPPORTED(fmi3GetInt64)
UNSUPPORTED(fmi3SetInt64)
UNSUPPORTED(fmi3GetUInt64)
UNSUPPORTED(fmi3SetUInt64)
UNSUPPORTED(fmi3GetBoolean)
UNSUPPORTED(fmi3SetBoolean)
UNSUPPORTED(fmi3GetString)
UNSUPPORTED(fmi3SetString)
UNSUPPORTED(fmi3GetBinary)
UNSUPPORTED(fmi3SetBinary)
UNSUPPORTED(fmi3GetClock)
UNSUPPORTED(fmi3SetClock)
UNSUPPORTED(fmi3GetNumberOfVariableDependencies)
UNSUPPORTED(fmi3GetVariableDependencies)
UNSUPPORTED(fmi3GetFMUState)
UNSUPPORTED(fmi3SetFMUState)
UNSUPPORTED(fmi3FreeFMUState)
UNSUPPORTED(fmi3SerializedFMUStateSize)
UNSUPPORTED(fmi3SerializeFMUState)
UNSUPPORTED(fmi3DeserializeFMUState)
UNSUPPORTED(fmi3GetDirectionalDerivative)
UNSUPPORTED(fmi3GetAdjointDerivative)
UNSUPPORTED(fmi3EnterConfigurationMode)
UNSUPPORTED(fmi3ExitConfigurationMode)
UNSUPPORTED(fmi3GetIntervalDecimal)
UNSUPPORTED(fmi3GetIntervalFraction)
UNSUPPORTED(fmi3GetShiftDecimal)
UNSUPPORTED(fmi3GetShiftFraction)
UNSUPPORTED(fmi3SetIntervalDecimal)
UNSUPPORTED(fmi3SetIntervalFraction)
UNSUPPORTED(fmi3SetShiftDecimal)
UNSUPPORTED(fmi3SetShiftFraction)
UNSUPPORTED(fmi3EvaluateDiscreteStates)
UNSUPPORTED(fmi3GetOutputDerivatives)
UNSUPPORTED(fmi3ActivateModelPartition)
UNSUPPORTED(fmi3InstantiateScheduledExecution)
UNSUPPORTED(fmi3EnterStepMode)
UNSUPPORTED(fmi3DoStep)
