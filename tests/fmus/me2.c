/* Test FMUs for FMI 2.0 Model Exchange, written in plain C as exporters generate them:
 * the master integrates the equations and handles the events. One model per build (its
 * model description is tests/fmus/<id>.xml; `cargo xtask fmus` packages them):
 *
 *   ME_BALL       a ball dropped from h (start 1 m): h' = v, v' = -g; a state event where h crosses
 *                 0 going down, at which v = -e v (the ball rests, v = 0 and no gravity,
 *                 once the rebound is slower than vMin); outputs the bounces counted and
 *                 the time of the last one (the event's time as the master located it)
 *   ME_STAIR      no continuous state: a counter raised by time events at t = 1, 2, 3, ...
 *                 (nextEventTime), and a stop time event at tStop (terminateSimulation)
 *   ME_VANDERPOL  x0' = x1, x1' = mu (1 - x0^2) x1 - x0 (stiff for large mu)
 *   ME_DAHLQUIST  x' = -k x, x(0) = 1; this one is also a Co-Simulation FMU, stepping
 *                 with the exact solution x(t + h) = x(t) exp(-k h)
 *
 * A NaN or infinite Real set is refused with fmi2Error, naming the variable. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GUID
#error "GUID must be defined"
#endif

#include "../c/fmi2_types.h"

typedef struct {
    fmi2Boolean newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;

#define EXPORT __attribute__((visibility("default")))
#define fmi2True 1
#define fmi2False 0

#if defined(ME_BALL)
#define NX 2
#define NZ 1
#define NR 8
enum { VR_H, VR_V, VR_DER_H, VR_DER_V, VR_G, VR_E, VR_VMIN, VR_LAST };
static const char *NAMES[] = {"h", "v", "der(h)", "der(v)", "g", "e", "vMin", "lastBounce"};
#elif defined(ME_STAIR)
#define NX 0
#define NZ 0
#define NR 1
enum { VR_TSTOP, VR_COUNTER };
static const char *NAMES[] = {"tStop", "counter"};
#elif defined(ME_VANDERPOL)
#define NX 2
#define NZ 0
#define NR 5
enum { VR_X0, VR_X1, VR_DER_X0, VR_DER_X1, VR_MU };
static const char *NAMES[] = {"x0", "x1", "der(x0)", "der(x1)", "mu"};
#elif defined(ME_DAHLQUIST)
#define NX 1
#define NZ 0
#define NR 3
enum { VR_X, VR_DER_X, VR_K };
static const char *NAMES[] = {"x", "der(x)", "k"};
#else
#error "define one of ME_BALL, ME_STAIR, ME_VANDERPOL, ME_DAHLQUIST"
#endif

typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    fmi2Type type;
    double time;
    double r[NR];     /* the Real variables, by value reference */
    int counter;      /* bounces or stair steps: the one Integer (value reference 0) */
    int resting, initialized;
} Model;

static void logf_(Model *m, fmi2Status s, const char *fmt, ...) {
    char buf[512];
    va_list ap;
    if (!m->cb.logger) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    m->cb.logger(m->cb.componentEnvironment, m->name, s, s == fmi2OK ? "logEvents" : "logStatusError", "%s", buf);
}

static void defaults(Model *m) {
    memset(m->r, 0, sizeof m->r);
    m->counter = 0;
    m->resting = 0;
#if defined(ME_BALL)
    m->r[VR_G] = 9.81;
    m->r[VR_E] = 0.7;
    m->r[VR_VMIN] = 0.1;
    m->r[VR_H] = 1.0;
    m->r[VR_LAST] = -1.0;
#elif defined(ME_STAIR)
    m->r[VR_TSTOP] = 1e300;
#elif defined(ME_VANDERPOL)
    m->r[VR_X0] = 2.0;
    m->r[VR_MU] = 1.0;
#else
    m->r[VR_X] = 1.0;
    m->r[VR_K] = 1.0;
#endif
}

/* The derivatives from the states. */
static void derivatives(Model *m) {
    (void)m;
#if defined(ME_BALL)
    m->r[VR_DER_H] = m->r[VR_V];
    m->r[VR_DER_V] = m->resting ? 0.0 : -m->r[VR_G];
#elif defined(ME_VANDERPOL)
    double x0 = m->r[VR_X0], x1 = m->r[VR_X1], mu = m->r[VR_MU];
    m->r[VR_DER_X0] = x1;
    m->r[VR_DER_X1] = mu * (1.0 - x0 * x0) * x1 - x0;
#elif defined(ME_DAHLQUIST)
    m->r[VR_DER_X] = -m->r[VR_K] * m->r[VR_X];
#endif
}

static const fmi2ValueReference STATES[] =
#if defined(ME_BALL)
    {VR_H, VR_V};
#elif defined(ME_VANDERPOL)
    {VR_X0, VR_X1};
#elif defined(ME_DAHLQUIST)
    {VR_X};
#else
    {0};
#endif

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Model *m;
    (void)resources; (void)visible; (void)logging;
    if (!cb || !cb->logger || !cb->allocateMemory) return NULL;
    if (!guid || strcmp(guid, GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "GUID %s is not %s", guid ? guid : "", GUID);
        return NULL;
    }
#ifndef ME_DAHLQUIST
    if (type != fmi2ModelExchange) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "this FMU is Model Exchange only");
        return NULL;
    }
#endif
    m = (Model *)cb->allocateMemory(1, sizeof(Model));
    if (!m) return NULL;
    m->cb = *cb;
    m->type = type;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    defaults(m);
    return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) {
    Model *m = (Model *)c;
    if (m) m->cb.freeMemory(m);
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stopDefined, fmi2Real stop) {
    Model *m = (Model *)c;
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    m->time = start;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    derivatives(m);
    m->initialized = 1;
    return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { defaults((Model *)c); return fmi2OK; }

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = (Model *)c;
    size_t i;
    derivatives(m);
    for (i = 0; i < n; i++) {
        if (vr[i] >= NR) return fmi2Error;
        v[i] = m->r[vr[i]];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = (Model *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] >= NR) return fmi2Error;
        if (!isfinite(v[i])) {
            logf_(m, fmi2Error, "fmi2SetReal: %s = %g is not a finite number", NAMES[vr[i]], v[i]);
            return fmi2Error;
        }
        m->r[vr[i]] = v[i];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        v[i] = ((Model *)c)->counter;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)c; (void)s; (void)n;
    return fmi2Error;
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)c; (void)s; (void)b; (void)n;
    return fmi2Error;
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)c; (void)b; (void)n; (void)s;
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                               const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                               fmi2Real dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return fmi2Error;
}

/* ---- Model Exchange ---- */

EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) {
    Model *m = (Model *)c;
    memset(e, 0, sizeof *e);
#if defined(ME_BALL)
    if (m->initialized && !m->resting && m->r[VR_H] <= 0.0 && m->r[VR_V] < 0.0) {
        m->r[VR_H] = 0.0;
        m->r[VR_V] = -m->r[VR_E] * m->r[VR_V];
        m->counter += 1;
        m->r[VR_LAST] = m->time;
        if (m->r[VR_V] < m->r[VR_VMIN]) {
            m->r[VR_V] = 0.0;
            m->resting = 1;
        }
        e->valuesOfContinuousStatesChanged = fmi2True;
        logf_(m, fmi2OK, "bounce %d at t = %.17g", m->counter, m->time);
    }
#elif defined(ME_STAIR)
    {
        double next = floor(m->time + 1e-9) + 1.0;
        int step = (int)floor(m->time + 1e-9);
        if (m->initialized && step > m->counter) m->counter = step;
        if (m->time >= m->r[VR_TSTOP] - 1e-9) e->terminateSimulation = fmi2True;
        e->nextEventTimeDefined = fmi2True;
        e->nextEventTime = next < m->r[VR_TSTOP] ? next : m->r[VR_TSTOP];
    }
#endif
    (void)m;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noPrior, fmi2Boolean *enter,
                                              fmi2Boolean *terminate) {
    (void)c; (void)noPrior;
    *enter = fmi2False;
    *terminate = fmi2False;
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    ((Model *)c)->time = t;
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    Model *m = (Model *)c;
    size_t i;
    if (n != NX) return fmi2Error;
    for (i = 0; i < n; i++) m->r[STATES[i]] = x[i];
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    Model *m = (Model *)c;
    size_t i;
    if (n != NX) return fmi2Error;
    for (i = 0; i < n; i++) x[i] = m->r[STATES[i]];
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t n) {
    Model *m = (Model *)c;
    size_t i;
    if (n != NX) return fmi2Error;
    derivatives(m);
    for (i = 0; i < n; i++) dx[i] = m->r[STATES[i] + NX];
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t n) {
    Model *m = (Model *)c;
    if (n != NZ) return fmi2Error;
#if defined(ME_BALL)
    z[0] = m->resting ? 1.0 : m->r[VR_H];
#endif
    (void)m; (void)z;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    size_t i;
    (void)c;
    for (i = 0; i < n; i++) x[i] = 1.0;
    return fmi2OK;
}

/* ---- Co-Simulation (the Dahlquist model only) ---- */

#if defined(ME_DAHLQUIST)
EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
    Model *m = (Model *)c;
    (void)noPrior;
    m->r[VR_X] *= exp(-m->r[VR_K] * h);
    m->time = t + h;
    return fmi2OK;
}
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = ((Model *)c)->time;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer o[], const fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v;
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                               const fmi2Integer o[], fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v;
    return fmi2Error;
}
#endif
