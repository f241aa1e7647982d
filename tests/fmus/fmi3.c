/* A test FMU for FMI 3.0 Co-Simulation import, written in plain C as an exporter's
 * generated code is: one input and one output of each scalar type FMI 3.0 has (but
 * Binary and Clock), a String parameter echoed to an output, an integrator, a step
 * counter and an array output. Built by `cargo xtask fmus` with tests/fmus/Fmi3Types.xml
 * into target/test-fmu/Fmi3Types.fmu.
 *
 *   y = k * u,  x = integral of u dt,  f32_out = 2 f32_in,  i8_out = i8_in + 1 (wrapping),
 *   u16_out = 2 u16_in (wrapping),  i32_out = -i32_in,  i64_out = i64_in + 1,
 *   u64_out = u64_in + 1,  b_out = !b_in,  label_out = label,  counter = steps taken,
 *   vec = [u, 2u, 3u].
 * Outputs are updated when a step ends and at exit from initialization mode. */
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
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean *, fmi3Float64 *);

#define EXPORT __attribute__((visibility("default")))

enum {
    VR_TIME = 0, VR_U, VR_Y, VR_K, VR_X, VR_F32_IN, VR_F32_OUT, VR_I8_IN, VR_I8_OUT, VR_U16_IN, VR_U16_OUT,
    VR_I32_IN, VR_I32_OUT, VR_I64_IN, VR_I64_OUT, VR_U64_IN, VR_U64_OUT, VR_B_IN, VR_B_OUT, VR_LABEL,
    VR_LABEL_OUT, VR_COUNTER, VR_VEC
};

typedef enum { INSTANTIATED, INITIALIZATION, STEP, TERMINATED } Mode;

typedef struct {
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    Mode mode;
    double time, u, k, x, y;
    float f32_in, f32_out;
    int8_t i8_in, i8_out;
    uint16_t u16_in, u16_out;
    int32_t i32_in, i32_out, counter;
    int64_t i64_in, i64_out;
    uint64_t u64_in, u64_out;
    bool b_in, b_out;
    char label[256], label_out[256];
    double vec[3];
} Instance;

static fmi3Status fail(Instance *m, const char *fmt, unsigned vr) {
    char buf[256];
    snprintf(buf, sizeof buf, fmt, vr);
    if (m && m->log) m->log(m->env, fmi3Error, "logStatusError", buf);
    return fmi3Error;
}

static void defaults(Instance *m) {
    m->mode = INSTANTIATED;
    m->time = m->u = m->x = m->y = 0.0;
    m->k = 2.0;
    m->f32_in = m->f32_out = 0.0f;
    m->i8_in = m->i8_out = 0;
    m->u16_in = m->u16_out = 0;
    m->i32_in = m->i32_out = m->counter = 0;
    m->i64_in = m->i64_out = 0;
    m->u64_in = m->u64_out = 0;
    m->b_in = false;
    m->b_out = true;
    snprintf(m->label, sizeof m->label, "%s", "fmi3");
    snprintf(m->label_out, sizeof m->label_out, "%s", "fmi3");
    m->vec[0] = m->vec[1] = m->vec[2] = 0.0;
}

static void update(Instance *m) {
    m->y = m->k * m->u;
    m->f32_out = 2.0f * m->f32_in;
    m->i8_out = (int8_t)(uint8_t)((uint8_t)m->i8_in + 1u);
    m->u16_out = (uint16_t)(m->u16_in * 2u);
    m->i32_out = m->i32_in == INT32_MIN ? INT32_MIN : -m->i32_in;
    m->i64_out = (int64_t)((uint64_t)m->i64_in + 1u);
    m->u64_out = m->u64_in + 1u;
    m->b_out = !m->b_in;
    snprintf(m->label_out, sizeof m->label_out, "%s", m->label);
    m->vec[0] = m->u;
    m->vec[1] = 2.0 * m->u;
    m->vec[2] = 3.0 * m->u;
}

EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi3OK;
}

EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                                fmi3Boolean logging, fmi3Boolean event_mode, fmi3Boolean early_return,
                                                const fmi3ValueReference required[], size_t n_required,
                                                fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                                fmi3IntermediateUpdateCallback intermediate) {
    Instance *m;
    (void)name; (void)resources; (void)visible; (void)logging; (void)early_return; (void)required; (void)n_required;
    (void)intermediate;
    if (!token || strcmp(token, GUID) != 0) {
        if (log) log(env, fmi3Error, "logStatusError", "wrong instantiationToken");
        return NULL;
    }
    if (event_mode) {
        if (log) log(env, fmi3Error, "logStatusError", "event mode is not supported");
        return NULL;
    }
    m = (Instance *)calloc(1, sizeof(Instance));
    if (!m) return NULL;
    m->env = env;
    m->log = log;
    defaults(m);
    return m;
}

EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                                 fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging;
    if (log) log(env, fmi3Error, "logStatusError", "this FMU is Co-Simulation only");
    return NULL;
}

EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                                      fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                                      void *clock_update, void *lock, void *unlock) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging; (void)clock_update; (void)lock; (void)unlock;
    if (log) log(env, fmi3Error, "logStatusError", "this FMU is Co-Simulation only");
    return NULL;
}

EXPORT void fmi3FreeInstance(fmi3Instance c) { free(c); }

EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tol_defined, fmi3Float64 tol, fmi3Float64 start,
                                              fmi3Boolean stop_defined, fmi3Float64 stop) {
    Instance *m = (Instance *)c;
    (void)tol_defined; (void)tol; (void)stop_defined; (void)stop;
    if (m->mode != INSTANTIATED) return fail(m, "fmi3EnterInitializationMode: not in the instantiated state%u", 0);
    m->time = start;
    m->mode = INITIALIZATION;
    return fmi3OK;
}

EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Instance *m = (Instance *)c;
    if (m->mode != INITIALIZATION) return fail(m, "fmi3ExitInitializationMode: not in initialization mode%u", 0);
    update(m);
    m->mode = STEP;
    return fmi3OK;
}

EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c) { return fail((Instance *)c, "fmi3EnterEventMode: no event mode%u", 0); }
EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance c) { (void)c; return fmi3OK; }
EXPORT fmi3Status fmi3Terminate(fmi3Instance c) { ((Instance *)c)->mode = TERMINATED; return fmi3OK; }
EXPORT fmi3Status fmi3Reset(fmi3Instance c) { defaults((Instance *)c); return fmi3OK; }

/* Getters and setters: one scalar per value reference, but `vec`, which takes three values. */
#define CHECK_COUNT(m, nvr, nv, fn)                                                                                            \
    do {                                                                                                                       \
        size_t need = 0;                                                                                                       \
        for (size_t i_ = 0; i_ < (nvr); i_++) need += vr[i_] == VR_VEC ? 3 : 1;                                                \
        if (need != (nv)) return fail((m), fn ": the number of values does not match the value references%u", 0);              \
    } while (0)

#define GETTER(Type, ctype, cases)                                                                                             \
    EXPORT fmi3Status fmi3Get##Type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, ctype v[], size_t nv) {         \
        Instance *m = (Instance *)c;                                                                                           \
        size_t k = 0;                                                                                                          \
        (void)v; (void)k;                                                                                                      \
        if (nv != nvr) return fail(m, "fmi3" #Type ": the number of values does not match the value references%u", 0);        \
        for (size_t i = 0; i < nvr; i++) {                                                                                     \
            switch (vr[i]) {                                                                                                   \
                cases default : return fail(m, "fmi3Get" #Type ": no " #Type " variable %u", vr[i]);                           \
            }                                                                                                                  \
        }                                                                                                                      \
        return fmi3OK;                                                                                                         \
    }

#define SETTER(Type, ctype, cases)                                                                                             \
    EXPORT fmi3Status fmi3Set##Type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const ctype v[], size_t nv) {   \
        Instance *m = (Instance *)c;                                                                                           \
        size_t k = 0;                                                                                                          \
        (void)v; (void)k;                                                                                                      \
        if (nv != nvr) return fail(m, "fmi3" #Type ": the number of values does not match the value references%u", 0);        \
        for (size_t i = 0; i < nvr; i++) {                                                                                     \
            switch (vr[i]) {                                                                                                   \
                cases default : return fail(m, "fmi3Set" #Type ": " #Type " variable %u cannot be set", vr[i]);                \
            }                                                                                                                  \
        }                                                                                                                      \
        return fmi3OK;                                                                                                         \
    }

EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[], size_t nv) {
    Instance *m = (Instance *)c;
    size_t k = 0;
    CHECK_COUNT(m, nvr, nv, "fmi3GetFloat64");
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_TIME: v[k++] = m->time; break;
        case VR_U: v[k++] = m->u; break;
        case VR_Y: v[k++] = m->y; break;
        case VR_K: v[k++] = m->k; break;
        case VR_X: v[k++] = m->x; break;
        case VR_VEC: v[k++] = m->vec[0]; v[k++] = m->vec[1]; v[k++] = m->vec[2]; break;
        default: return fail(m, "fmi3GetFloat64: no Float64 variable %u", vr[i]);
        }
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 v[], size_t nv) {
    Instance *m = (Instance *)c;
    size_t k = 0;
    CHECK_COUNT(m, nvr, nv, "fmi3SetFloat64");
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_U: m->u = v[k++]; break;
        case VR_K:
            if (m->mode != INSTANTIATED && m->mode != INITIALIZATION) return fail(m, "fmi3SetFloat64: k (%u) is fixed after initialization", vr[i]);
            m->k = v[k++];
            break;
        default: return fail(m, "fmi3SetFloat64: Float64 variable %u cannot be set", vr[i]);
        }
    }
    return fmi3OK;
}

GETTER(Float32, fmi3Float32, case VR_F32_IN : v[k++] = m->f32_in; break; case VR_F32_OUT : v[k++] = m->f32_out; break;)
SETTER(Float32, fmi3Float32, case VR_F32_IN : m->f32_in = v[k++]; break;)
GETTER(Int8, fmi3Int8, case VR_I8_IN : v[k++] = m->i8_in; break; case VR_I8_OUT : v[k++] = m->i8_out; break;)
SETTER(Int8, fmi3Int8, case VR_I8_IN : m->i8_in = v[k++]; break;)
GETTER(UInt8, fmi3UInt8, )
SETTER(UInt8, fmi3UInt8, )
GETTER(Int16, fmi3Int16, )
SETTER(Int16, fmi3Int16, )
GETTER(UInt16, fmi3UInt16, case VR_U16_IN : v[k++] = m->u16_in; break; case VR_U16_OUT : v[k++] = m->u16_out; break;)
SETTER(UInt16, fmi3UInt16, case VR_U16_IN : m->u16_in = v[k++]; break;)
GETTER(Int32, fmi3Int32, case VR_I32_IN : v[k++] = m->i32_in; break; case VR_I32_OUT : v[k++] = m->i32_out; break;
       case VR_COUNTER : v[k++] = m->counter; break;)
SETTER(Int32, fmi3Int32, case VR_I32_IN : m->i32_in = v[k++]; break;)
GETTER(UInt32, fmi3UInt32, )
SETTER(UInt32, fmi3UInt32, )
GETTER(Int64, fmi3Int64, case VR_I64_IN : v[k++] = m->i64_in; break; case VR_I64_OUT : v[k++] = m->i64_out; break;)
SETTER(Int64, fmi3Int64, case VR_I64_IN : m->i64_in = v[k++]; break;)
GETTER(UInt64, fmi3UInt64, case VR_U64_IN : v[k++] = m->u64_in; break; case VR_U64_OUT : v[k++] = m->u64_out; break;)
SETTER(UInt64, fmi3UInt64, case VR_U64_IN : m->u64_in = v[k++]; break;)
GETTER(Boolean, fmi3Boolean, case VR_B_IN : v[k++] = m->b_in; break; case VR_B_OUT : v[k++] = m->b_out; break;)
SETTER(Boolean, fmi3Boolean, case VR_B_IN : m->b_in = v[k++]; break;)
GETTER(String, fmi3String, case VR_LABEL : v[k++] = m->label; break; case VR_LABEL_OUT : v[k++] = m->label_out; break;)

EXPORT fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3String v[], size_t nv) {
    Instance *m = (Instance *)c;
    (void)nv;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_LABEL || !v[i]) return fail(m, "fmi3SetString: String variable %u cannot be set", vr[i]);
        if (m->mode != INSTANTIATED && m->mode != INITIALIZATION) return fail(m, "fmi3SetString: label (%u) is fixed after initialization", vr[i]);
        snprintf(m->label, sizeof m->label, "%s", v[i]);
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean no_prior, fmi3Boolean *event_needed,
                             fmi3Boolean *terminate, fmi3Boolean *early_return, fmi3Float64 *last_time) {
    Instance *m = (Instance *)c;
    (void)no_prior;
    if (m->mode != STEP) return fail(m, "fmi3DoStep: not in step mode%u", 0);
    if (!(h > 0.0)) return fail(m, "fmi3DoStep: the step size must be positive%u", 0);
    m->x += m->u * h;
    m->time = t + h;
    m->counter += 1;
    update(m);
    if (event_needed) *event_needed = false;
    if (terminate) *terminate = false;
    if (early_return) *early_return = false;
    if (last_time) *last_time = m->time;
    return fmi3OK;
}

/* What this FMU does not support: FMU states, derivatives, clocks, binaries, event
 * handling, Model Exchange and Scheduled Execution (canGetAndSetFMUState is false and
 * no such variables are declared). Each answers fmi3Error and reads none of its other
 * arguments. */
#define UNSUPPORTED(name)                                                                                                      \
    EXPORT fmi3Status name(fmi3Instance c) { return fail((Instance *)c, #name ": not supported by this FMU%u", 0); }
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
UNSUPPORTED(fmi3UpdateDiscreteStates)
UNSUPPORTED(fmi3EnterContinuousTimeMode)
UNSUPPORTED(fmi3CompletedIntegratorStep)
UNSUPPORTED(fmi3SetTime)
UNSUPPORTED(fmi3SetContinuousStates)
UNSUPPORTED(fmi3GetContinuousStateDerivatives)
UNSUPPORTED(fmi3GetEventIndicators)
UNSUPPORTED(fmi3GetContinuousStates)
UNSUPPORTED(fmi3GetNominalsOfContinuousStates)
UNSUPPORTED(fmi3GetNumberOfEventIndicators)
UNSUPPORTED(fmi3GetNumberOfContinuousStates)
UNSUPPORTED(fmi3GetOutputDerivatives)
UNSUPPORTED(fmi3ActivateModelPartition)
